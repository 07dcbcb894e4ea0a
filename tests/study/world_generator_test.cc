// The world generator of studies (issue 13): drawn worlds are valid world files, settle on the
// bench, follow the distribution and are reproducible from their seed.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "core/yaml_reader.h"
#include "sim/test_bench.h"
#include "sim/world_writer.h"
#include "study/study_file.h"
#include "study/world_generator.h"

namespace cogrec::study {
namespace {

namespace fs = std::filesystem;

// A file of this process's own: ctest runs each test as its own process, two at a time.
fs::path TempFile(const std::string& name) {
  return fs::temp_directory_path() / ("cogrec_" + std::to_string(::getpid()) + "_" + name);
}

WorldDistribution Distribution(const std::string& yaml) {
  const fs::path file = TempFile("distribution.yaml");
  std::ofstream(file) << "base: " << COGREC_SOURCE_DIR << "/worlds/homemate_room.yaml\n" << yaml;
  const YamlReader reader = YamlReader::LoadFile(file.string());
  fs::remove(file);
  return ReadWorldDistribution(reader, WorldDistribution{});
}

std::string WorldText(const sim::WorldConfig& world) {
  const fs::path file = TempFile("generated_world.yaml");
  sim::WriteWorldFile(world, file.string());
  std::stringstream text;
  text << std::ifstream(file).rdbuf();
  fs::remove(file);
  return text.str();
}

TEST(WorldGenerator, SameSeedSameWorldOtherSeedOther) {
  const WorldGenerator generator(Distribution("tables: {count: [1, 3], centred: false}\n"
                                              "clutter: {count: [2, 6]}\n"),
                                 "yellow_cup");
  EXPECT_EQ(WorldText(generator.Make(17).world), WorldText(generator.Make(17).world));
  EXPECT_NE(WorldText(generator.Make(17).world), WorldText(generator.Make(18).world));
  EXPECT_NE(WorldText(generator.Make(17, 0).world), WorldText(generator.Make(17, 1).world));
}

TEST(WorldGenerator, WorldsFollowTheDistribution) {
  const WorldGenerator generator(
      Distribution("tables: {count: [1, 3], x_m: [0.6, 0.8], y_m: [0.6, 0.7], centred: false,"
                   " gap_m: 0.6}\n"
                   "clutter: {count: [2, 4]}\n"
                   "occluders: {count: [1, 2], where: between_target_and_start}\n"
                   "light_scale: [0.5, 0.9]\nrobot_start: random\n"),
      "red_can");
  int table_counts[4] = {0, 0, 0, 0};
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    const GeneratedWorld drawn = generator.Make(seed);
    const sim::WorldConfig& w = drawn.world;
    ASSERT_GE(w.tables.size(), 1u);
    ASSERT_LE(w.tables.size(), 3u);
    ++table_counts[w.tables.size()];
    for (std::size_t a = 0; a < w.tables.size(); ++a) {
      EXPECT_GE(w.tables[a].size_m[0], 0.6);
      EXPECT_LE(w.tables[a].size_m[0], 0.8);
      for (std::size_t b = a + 1; b < w.tables.size(); ++b) {
        const double gx = std::abs(w.tables[a].center_m[0] - w.tables[b].center_m[0]) -
                          (w.tables[a].size_m[0] + w.tables[b].size_m[0]) / 2;
        const double gy = std::abs(w.tables[a].center_m[1] - w.tables[b].center_m[1]) -
                          (w.tables[a].size_m[1] + w.tables[b].size_m[1]) / 2;
        EXPECT_GE(std::max(gx, gy), 0.6) << "seed " << seed << ": tables " << a << ", " << b;
      }
    }
    int targets = 0;
    for (const sim::ObjectConfig& o : w.objects) targets += o.model == "red_can";
    EXPECT_EQ(targets, 1) << "seed " << seed;
    EXPECT_GE(drawn.occluders, 1) << "seed " << seed;
    EXPECT_GE(drawn.light_scale, 0.5);
    EXPECT_LE(drawn.light_scale, 0.9);
    EXPECT_GT(w.robot.start_x_m, 0.0);
    EXPECT_LT(w.robot.start_x_m, w.room.width_m);
  }
  // Every table count of the interval is drawn.
  EXPECT_GT(table_counts[1], 0);
  EXPECT_GT(table_counts[2], 0);
}

TEST(WorldGenerator, WrittenWorldsLoadBackAndSettle) {
  const WorldGenerator generator(
      Distribution("tables: {count: [1, 2], centred: false}\n"
                   "clutter: {count: [3, 6], placement: [apart, touching]}\n"
                   "occluders: {count: [2, 2], where: around_target}\n"),
      "yellow_cup");
  int settled = 0;
  const int worlds = 8;
  for (std::uint32_t seed = 100; seed < 100 + worlds; ++seed) {
    const GeneratedWorld drawn = generator.Make(seed);
    const fs::path file = TempFile("settle_world.yaml");
    sim::WriteWorldFile(drawn.world, file.string());
    const sim::WorldConfig loaded = sim::LoadWorldConfig(file.string());
    ASSERT_EQ(loaded.objects.size(), drawn.world.objects.size());
    ASSERT_EQ(loaded.tables.size(), drawn.world.tables.size());
    // Angles go through degrees in the file: the first round trip may move the last bit of a
    // yaw, after which the file is a fixed point.
    for (std::size_t k = 0; k < loaded.objects.size(); ++k) {
      EXPECT_NEAR(loaded.objects[k].placement.fixed_yaw_rad,
                  drawn.world.objects[k].placement.fixed_yaw_rad, 1e-12);
      EXPECT_EQ(loaded.objects[k].placement.fixed_xy_m, drawn.world.objects[k].placement.fixed_xy_m);
    }
    const std::string text = WorldText(loaded);
    sim::WriteWorldFile(loaded, file.string());
    EXPECT_EQ(WorldText(sim::LoadWorldConfig(file.string())), text) << "seed " << seed;
    fs::remove(file);
    try {
      sim::TestBench bench(loaded, sim::TestBenchOptions{});
      EXPECT_EQ(bench.physics().objects().size(), loaded.objects.size());
      ++settled;
    } catch (const InputError& e) {
      ADD_FAILURE() << "seed " << seed << " did not settle: " << e.what();
    }
  }
  EXPECT_EQ(settled, worlds);
}

// Stacked clutter: pairs whose second stands on the first's top, written as `on:` and settled
// by the physics on that top (a world the physics rejects is drawn again, as a study does).
TEST(WorldGenerator, StackedClutterStandsOnItsSupports) {
  const WorldGenerator generator(
      Distribution("clutter: {count: [6, 8], placement: [stacked]}\n"), "yellow_cup");
  int stacked = 0, settled = 0;
  for (std::uint32_t seed = 200; seed < 206; ++seed) {
    for (int attempt = 0; attempt < 5; ++attempt) {
      const GeneratedWorld drawn = generator.Make(seed, attempt);
      const fs::path file = TempFile("stacked_world.yaml");
      sim::WriteWorldFile(drawn.world, file.string());
      const sim::WorldConfig loaded = sim::LoadWorldConfig(file.string());
      fs::remove(file);
      std::unique_ptr<sim::TestBench> bench;
      try {
        bench = std::make_unique<sim::TestBench>(loaded, sim::TestBenchOptions{});
      } catch (const InputError&) {
        continue;
      }
      ++settled;
      const double top_z = loaded.tables.front().size_m[2];
      const auto& objects = bench->physics().objects();
      for (std::size_t k = 0; k < loaded.objects.size(); ++k) {
        if (!loaded.objects[k].placement.Stacked()) {
          EXPECT_NEAR(objects[k].X_WO.translation().z(), top_z, 0.002) << objects[k].name;
          continue;
        }
        ++stacked;
        EXPECT_GT(objects[k].X_WO.translation().z(), top_z + 0.02) << objects[k].name;
      }
      break;
    }
  }
  EXPECT_EQ(settled, 6);
  EXPECT_GE(stacked, 6);
}

TEST(WorldGenerator, BadDistributionsNameTheKey) {
  EXPECT_THROW(
      {
        try {
          Distribution("tables: {count: [0, 4]}\n");
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("tables.count"), std::string::npos) << e.what();
          throw;
        }
      },
      InputError);
  EXPECT_THROW(Distribution("clutter: {placement: [piled]}\n"), InputError);
  EXPECT_THROW(Distribution("occluders: {where: behind_the_sofa}\n"), InputError);
  EXPECT_THROW(Distribution("light_scale: [0.9, 0.5]\n"), InputError);
  EXPECT_THROW(Distribution("colour: red\n"), InputError);
  EXPECT_THROW(WorldGenerator(Distribution("clutter: {models: [no_such_model]}\n"), "yellow_cup"),
               InputError);
  EXPECT_THROW(WorldGenerator(Distribution(""), "cereal_box_a"), InputError);
}

TEST(StudyFile, WorldSeedsDependOnTheirCellOnly) {
  const StudyConfig study =
      LoadStudy(std::string(COGREC_SOURCE_DIR) + "/tests/study/data/tiny_study.yaml");
  ASSERT_EQ(study.worlds(), 6);
  EXPECT_EQ(study.trial_count(), 12);
  const WorldKey key = KeyOf(study, 4);
  EXPECT_EQ(study.conditions[key.condition].name, "hidden");
  EXPECT_EQ(key.run, 1);
  EXPECT_EQ(key.seed, Fnv1a32("5/hidden/yellow_cup/1") & 0x7fffffffu);
  std::set<std::uint32_t> seeds;
  for (int w = 0; w < study.worlds(); ++w) seeds.insert(KeyOf(study, w).seed);
  EXPECT_EQ(seeds.size(), 6u);
}

// LoadStudy measures each catalogue's footprints once; generators given them draw the very worlds
// of generators that measure their own.
TEST(StudyFile, FootprintsAreMeasuredOnceAndDrawTheSameWorlds) {
  const StudyConfig study =
      LoadStudy(std::string(COGREC_SOURCE_DIR) + "/tests/study/data/tiny_study.yaml");
  ASSERT_EQ(study.footprints.size(), 1u) << "one base world, one catalogue";
  const std::vector<ModelFootprint>& footprints = study.footprints.begin()->second;
  ASSERT_FALSE(footprints.empty());
  for (const ModelFootprint& f : footprints) {
    EXPECT_GT(f.half_x_m, 0.0) << f.model;
    EXPECT_GT(f.half_y_m, 0.0) << f.model;
  }
  FootprintCache cache = study.footprints;
  for (const Condition& condition : study.conditions) {
    for (const std::string& target : study.targets) {
      const WorldGenerator shared(condition.worlds, target, &cache);
      const WorldGenerator own(condition.worlds, target);
      EXPECT_EQ(WorldText(shared.Make(7).world), WorldText(own.Make(7).world))
          << condition.name << ", " << target;
    }
  }
  EXPECT_EQ(cache.size(), 1u) << "nothing measured again";
}

}  // namespace
}  // namespace cogrec::study
