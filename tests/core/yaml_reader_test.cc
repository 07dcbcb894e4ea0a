#include "core/yaml_reader.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/input_error.h"

namespace cogrec {
namespace {

namespace fs = std::filesystem;

// Each test writes its YAML into a fresh folder of its own under the system temp dir.
class YamlReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("cogrec_yaml_reader_test_" + std::string(info->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }

  // Loads `text` as the file "config.yaml".
  YamlReader Load(const std::string& text) { return YamlReader::LoadFile(Write(kName, text)); }
  std::string File() const { return (dir_ / kName).string(); }

  static constexpr const char* kName = "config.yaml";
  fs::path dir_;
};

// The message of the InputError that `body` throws, or "no error".
template <typename Body>
std::string ErrorOf(Body body) {
  try {
    body();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST_F(YamlReaderTest, MissingFile) {
  const std::string path = (dir_ / "absent.yaml").string();
  EXPECT_EQ(ErrorOf([&] { YamlReader::LoadFile(path); }), path + ": cannot read: no such file");
}

// yaml-cpp reports the line where it noticed the error: here the one after the open bracket.
TEST_F(YamlReaderTest, MalformedYamlNamesFileAndLine) {
  const std::string path = Write(kName, "a: 1\nb: [1, 2\nc: 3\n");
  const std::string error = ErrorOf([&] { YamlReader::LoadFile(path); });
  EXPECT_EQ(error.rfind(path + ":3: invalid YAML: ", 0), 0u) << error;
}

TEST_F(YamlReaderTest, TopLevelMustBeMapping) {
  const std::string path = Write(kName, "- 1\n- 2\n");
  EXPECT_EQ(ErrorOf([&] { YamlReader::LoadFile(path); }),
            path + ": must be a YAML mapping at the top level");
}

TEST_F(YamlReaderTest, Number) {
  const YamlReader r = Load("a: 1.5\nb: abc\nc: ~\nd: [1]\ne: 0\nf: -1\n");
  EXPECT_EQ(r.Number("a"), 1.5);
  EXPECT_FALSE(r.Has("c")) << "null reads as absent";
  EXPECT_EQ(r.Number("absent", 3.0), 3.0);
  EXPECT_EQ(ErrorOf([&] { r.Number("b"); }), File() + ": b: must be a number, got abc");
  EXPECT_EQ(ErrorOf([&] { r.Number("d"); }), File() + ": d: must be a number, got [1]");
  EXPECT_EQ(ErrorOf([&] { r.Number("absent"); }), File() + ": absent: is required but missing");
  EXPECT_EQ(ErrorOf([&] { r.PositiveNumber("e"); }),
            File() + ": e: must be a positive number, got 0");
  EXPECT_EQ(ErrorOf([&] { r.NonNegativeNumber("f", 1.0); }),
            File() + ": f: must be zero or positive, got -1");
  EXPECT_EQ(r.NonNegativeNumber("e", 1.0), 0.0);
}

TEST_F(YamlReaderTest, IntegerBoolString) {
  const YamlReader r = Load("n: 7\nx: 1.5\nflag: true\nbad: maybe\ns: hello\nlist: [a]\n");
  EXPECT_EQ(r.Integer("n", 0), 7);
  EXPECT_EQ(ErrorOf([&] { r.Integer("x", 0); }), File() + ": x: must be a whole number, got 1.5");
  EXPECT_TRUE(r.Bool("flag", false));
  EXPECT_EQ(ErrorOf([&] { r.Bool("bad", false); }),
            File() + ": bad: must be true or false, got maybe");
  EXPECT_EQ(r.String("s"), "hello");
  EXPECT_EQ(r.String("absent", "fallback"), "fallback");
  EXPECT_EQ(ErrorOf([&] { r.String("list"); }), File() + ": list: must be a string, got [a]");
}

TEST_F(YamlReaderTest, Numbers) {
  const YamlReader r =
      Load("size_m: [0.6, 0.6, 0.73]\nneg: [0.6, -0.6, 0.73]\nshort: [1, 2]\nword: big\n"
           "mixed: [1, x, 3]\n");
  EXPECT_EQ(r.Numbers("size_m", 3, /*positive=*/true), (std::vector<double>{0.6, 0.6, 0.73}));
  EXPECT_EQ(r.Numbers("neg", 3), (std::vector<double>{0.6, -0.6, 0.73}));
  EXPECT_EQ(ErrorOf([&] { r.Numbers("neg", 3, /*positive=*/true); }),
            File() + ": neg: must be 3 positive numbers, got [0.6, -0.6, 0.73]");
  EXPECT_EQ(ErrorOf([&] { r.Numbers("short", 3); }),
            File() + ": short: must be 3 numbers, got [1, 2]");
  EXPECT_EQ(ErrorOf([&] { r.Numbers("word", 2); }), File() + ": word: must be 2 numbers, got big");
  EXPECT_EQ(ErrorOf([&] { r.Numbers("mixed", 3); }),
            File() + ": mixed: must be 3 numbers, got [1, x, 3]");
  EXPECT_EQ(r.Numbers("absent", 2, {1.0, 2.0}), (std::vector<double>{1.0, 2.0}));
}

TEST_F(YamlReaderTest, ChoiceListsValidValues) {
  const YamlReader r = Load("planner: astar\ncontext: egl\n");
  const std::vector<std::string> planners{"proposed", "random", "coverage"};
  EXPECT_EQ(ErrorOf([&] { r.Choice("planner", planners, "proposed"); }),
            File() + ": planner: unknown value 'astar' (valid: proposed, random, coverage)");
  EXPECT_EQ(r.Choice("context", {"osmesa", "egl"}, "osmesa"), "egl");
  EXPECT_EQ(r.Choice("absent", planners, "random"), "random");
}

TEST_F(YamlReaderTest, FinishRejectsUnknownKeysAndListsValidOnes) {
  const YamlReader r = Load("b: 1\na: 2\ncolour: red\n");
  r.Number("b");
  r.Number("a");
  r.Has("never_given");
  EXPECT_EQ(ErrorOf([&] { r.Finish(); }),
            File() + ": colour: unknown key (valid keys here: a, b, never_given)");
  r.String("colour");
  EXPECT_EQ(ErrorOf([&] { r.Finish(); }), "no error");
}

// yaml-cpp would keep one of the two silently.
TEST_F(YamlReaderTest, AKeyGivenTwiceIsAnError) {
  EXPECT_EQ(ErrorOf([&] { Load("a: 1\nkinect: {ideal: false}\nkinect: {min_range_m: 0.8}\n"); }),
            File() + ": kinect: given twice (lines 2 and 3)");
  const YamlReader r = Load("room: {width_m: 2.2, width_m: 3}\n");
  EXPECT_EQ(ErrorOf([&] { r.Map("room"); }), File() + ": room.width_m: given twice (lines 1 and 1)");
}

TEST_F(YamlReaderTest, NestedKeyPaths) {
  const YamlReader r =
      Load("room: {width_m: 2.2, colour: red}\ntables:\n  - {name: a}\n  - {name: b, hight: 1}\n"
           "bad_list: 3\nbad_items: [3]\n");
  const YamlReader room = r.Map("room");
  room.Number("width_m");
  EXPECT_EQ(ErrorOf([&] { room.Finish(); }),
            File() + ": room.colour: unknown key (valid keys here: width_m)");

  const std::vector<YamlReader> tables = r.MapList("tables");
  ASSERT_EQ(tables.size(), 2u);
  tables[1].String("name");
  EXPECT_EQ(ErrorOf([&] { tables[1].Finish(); }),
            File() + ": tables[1].hight: unknown key (valid keys here: name)");
  EXPECT_EQ(ErrorOf([&] { r.MapList("bad_list"); }), File() + ": bad_list: must be a list, got 3");
  EXPECT_EQ(ErrorOf([&] { r.MapList("bad_items"); }),
            File() + ": bad_items[0]: must be a mapping, got 3");
  EXPECT_EQ(ErrorOf([&] { r.MapList("absent", /*required=*/true); }),
            File() + ": absent: is required but missing");
  EXPECT_TRUE(r.MapList("absent").empty());
  EXPECT_EQ(ErrorOf([&] { r.Map("absent"); }), File() + ": absent: is required but missing");
  EXPECT_EQ(ErrorOf([&] { r.Map("bad_list"); }), File() + ": bad_list: must be a mapping, got 3");
  EXPECT_EQ(r.Where(), File() + ": (top level)");
  EXPECT_EQ(r.OptionalMap("absent").Where("x"), File() + ": absent.x");
}

TEST_F(YamlReaderTest, ExistingPathResolvesAgainstTheFilesFolder) {
  Write("meshes/cup.obj", "");
  const std::string path =
      Write("worlds/room.yaml", "mesh: ../meshes/cup.obj\nmissing: ../meshes/none.obj\n");
  const YamlReader r = YamlReader::LoadFile(path);
  EXPECT_EQ(r.ExistingPath("mesh"), (dir_ / "meshes/cup.obj").string());
  EXPECT_EQ(ErrorOf([&] { r.ExistingPath("missing"); }),
            path + ": missing: file not found: " + (dir_ / "meshes/none.obj").string());
}

// Found by fuzz/scenario_loader_fuzz: a name the file system refuses (longer than NAME_MAX) is a
// file not found, not a filesystem_error escaping the loader.
TEST_F(YamlReaderTest, ExistingPathCallsANameTooLongNotFound) {
  const std::string name(300, 'w');
  const std::string path = Write("worlds/room.yaml", "mesh: " + name + "\n");
  const YamlReader r = YamlReader::LoadFile(path);
  EXPECT_EQ(ErrorOf([&] { r.ExistingPath("mesh"); }),
            path + ": mesh: file not found: " + (dir_ / "worlds" / name).string());
}

TEST_F(YamlReaderTest, ExistingPathTakesAbsolutePaths) {
  const std::string mesh = Write("cup.obj", "");
  const YamlReader r = Load("mesh: " + mesh + "\n");
  EXPECT_EQ(r.ExistingPath("mesh"), mesh);
}

TEST_F(YamlReaderTest, NumberListTakesAnyLengthAndRejectsTheRest) {
  const YamlReader reader = Load("pans: [0, 45, 90.5]\nempty: []\nwords: [a, 1]\n");
  EXPECT_EQ(reader.NumberList("pans", {}), (std::vector<double>{0, 45, 90.5}));
  EXPECT_EQ(reader.NumberList("absent", {7.0}), (std::vector<double>{7.0}));
  EXPECT_EQ(ErrorOf([&] { reader.NumberList("empty", {}); }),
            File() + ": empty: must be a non-empty list of numbers, got []");
  EXPECT_EQ(ErrorOf([&] { reader.NumberList("words", {}); }),
            File() + ": words: must be a non-empty list of numbers, got [a, 1]");
}

}  // namespace
}  // namespace cogrec
