// CommandOptions: one declaration per option gives --help, the range checks and IsValid errors in
// the terms of the flag the user typed.
#include "app/command_options.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cogrec::app {
namespace {

// A params struct as the libraries write them: IsValid names its own fields.
struct FakeParams {
  std::vector<double> bins_m = {1.0, 2.0};
  int bin = 1;
  bool IsValid(std::string* error) const {
    if (bins_m.size() < 2) return *error = "FakeParams.bins_m: must hold 2 bins", false;
    if (bin > 3) return *error = "FakeParams.bin: must be at most 3", false;
    return true;
  }
};

struct Flags {
  FakeParams params;
  int azimuths = 4;
  double posterior = 0.5;
  std::optional<double> pan_deg;
  sim::GlContextKind context = sim::GlContextKind::kOsmesa;
  std::string out;
};

// A command with one option of each kind, declared afresh for each parse.
struct Command {
  Command() : options(&app) {
    options.List("--bins", &flags.params.bins_m, "Bins [m]").ShowDefault().Sets("FakeParams.bins_m");
    options.Value("--bin", &flags.params.bin, "A bin").Sets("FakeParams.bin");
    options.Value("--azimuths", &flags.azimuths, "Azimuths").ShowDefault().AtLeast(1);
    options.Value("--posterior", &flags.posterior, "Posterior").InRange(0.0, 1.0);
    options.Value("--pan", &flags.pan_deg, "Pan [deg]").InRange(-90.0, 90.0);
    options.GlContext(&flags.context);
    options.Value("--out", &flags.out, "Output").Required();
  }

  // The message Check() and CheckParams() throw for `args`, or "" when they pass.
  std::string ErrorOf(std::vector<std::string> args) {
    std::reverse(args.begin(), args.end());
    app.parse(args);
    try {
      options.Check();
      options.CheckParams(flags.params);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  CLI::App app{"test"};
  Flags flags;
  CommandOptions options;
};

class CommandOptionsTest : public ::testing::Test {
 protected:
  std::string ErrorOf(std::vector<std::string> args) { return Command().ErrorOf(std::move(args)); }

  Command command_;
  CLI::App& app_ = command_.app;
  Flags& flags_ = command_.flags;
};

TEST_F(CommandOptionsTest, GoodValuesReachTheirTargets) {
  EXPECT_EQ(command_.ErrorOf({"--bins", "0.5,1.5,2.5", "--azimuths", "7", "--context", "egl", "--pan",
                     "-20", "--out", "x"}),
            "");
  EXPECT_EQ(flags_.params.bins_m, (std::vector<double>{0.5, 1.5, 2.5}));
  EXPECT_EQ(flags_.azimuths, 7);
  EXPECT_EQ(flags_.context, sim::GlContextKind::kEgl);
  ASSERT_TRUE(flags_.pan_deg.has_value());
  EXPECT_EQ(*flags_.pan_deg, -20.0);
  EXPECT_EQ(flags_.posterior, 0.5);
}

TEST_F(CommandOptionsTest, RangesNameTheFlagAndTheValue) {
  EXPECT_EQ(ErrorOf({"--azimuths", "0", "--out", "x"}), "--azimuths: must be at least 1, got 0");
  EXPECT_EQ(ErrorOf({"--posterior", "1.5", "--out", "x"}),
            "--posterior: must be in [0, 1], got 1.5");
  EXPECT_EQ(ErrorOf({"--pan", "120", "--out", "x"}), "--pan: must be in [-90, 90], got 120");
  EXPECT_EQ(ErrorOf({"--posterior", "nan", "--out", "x"}),
            "--posterior: must be in [0, 1], got nan");
}

TEST_F(CommandOptionsTest, ParamsErrorsNameTheFlagNotTheField) {
  EXPECT_EQ(ErrorOf({"--bins", "1", "--out", "x"}), "--bins: must hold 2 bins");
  // "FakeParams.bin" starts "FakeParams.bins_m" too: each field is matched whole.
  EXPECT_EQ(ErrorOf({"--bin", "4", "--out", "x"}), "--bin: must be at most 3");
}

TEST_F(CommandOptionsTest, ParsedOptionsThrowNamingTheFlag) {
  EXPECT_EQ(ErrorOf({"--context", "vulkan", "--out", "x"}),
            "--context: unknown GL context 'vulkan' (valid: osmesa, egl)");
}

TEST_F(CommandOptionsTest, WrongKindsAndMissingRequiredFailInParsing) {
  EXPECT_THROW(app_.parse(std::vector<std::string>{"x", "--out", "many", "--azimuths"}),
               CLI::ParseError);
  CLI::App other{"other"};
  int value = 0;
  CommandOptions options(&other);
  options.Value("--n", &value, "N").Required();
  EXPECT_THROW(other.parse(std::vector<std::string>{}), CLI::RequiredError);
}

TEST_F(CommandOptionsTest, HelpShowsEveryFlagItsDefaultAndItsRange) {
  const std::string help = app_.help();
  for (const char* text : {"--bins", "--azimuths", "--posterior", "--context", "--out",
                           "(at least 1)", "(in [0, 1])", "Offscreen GL context: osmesa or egl",
                           "osmesa"}) {
    EXPECT_NE(help.find(text), std::string::npos) << text << " not in\n" << help;
  }
}

}  // namespace
}  // namespace cogrec::app
