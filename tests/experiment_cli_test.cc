// End-to-end: the built `drogue experiment` runs a one-frame smoke experiment, prints
// experiment.json with --json and writes it with results.jsonl and the dataset; a bad method
// is rejected with exit status 2 and a message naming it.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_drogue.h"

namespace {

namespace fs = std::filesystem;

TEST(ExperimentCli, SmokeRunPrintsAndWritesTheExperimentJson) {
  const fs::path out = fs::temp_directory_path() / "drogue_experiment_cli_test";
  fs::remove_all(out);
  const CommandRun run = RunDrogue("experiment --suite smoke --methods box --frames-per-group 1 "
                                   "--no-plots --json --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json printed = nlohmann::json::parse(run.out);
  EXPECT_EQ(printed["suite"], "smoke");
  EXPECT_EQ(printed["frames"], 1);
  ASSERT_EQ(printed["methods"].size(), 1u);
  EXPECT_EQ(printed["methods"][0]["method"], "box");
  EXPECT_EQ(printed["methods"][0]["lost"], 0);
  std::ifstream written(out / "experiment.json");
  ASSERT_TRUE(written.good());
  EXPECT_EQ(nlohmann::json::parse(written), printed);
  EXPECT_TRUE(fs::exists(out / "results.jsonl"));
  EXPECT_TRUE(fs::exists(out / "data" / "groundtruth.csv"));
}

TEST(ExperimentCli, RejectsAnUnknownMethodWithExitTwo) {
  const CommandRun run = RunDrogue("experiment --suite smoke --methods box,no-such-method --out " +
                                   (fs::temp_directory_path() / "drogue_experiment_cli_bad").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no-such-method"), std::string::npos) << run.err;
}

}  // namespace
