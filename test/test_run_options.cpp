// The run's option table: every option parses, changes its own stage, reads
// back, and appears in the help and the JSON report.
#include "cli/arguments.h"
#include "cli/run_options.h"

#include <mlsurf/error.h>

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

using namespace mlsurf;
using namespace mlsurf::cli;

namespace {

// A value other than the default for every option of the table. A new option
// without one fails EveryOptionHasAnExampleHere, so none goes untested.
const std::map<std::string, std::string> example_values = {
    {"--method", "rimls"},          {"--sigma-r", "0.7"},        {"--sigma-n", "0.25"},
    {"--iterations", "4"},          {"--degree", "1"},           {"--weight", "gaussian"},
    {"--power", "3"},               {"--radius", "8s"},          {"--epsilon", "0.02d"},
    {"--far-field-weight", "0.3"},  {"--hole-margin", "3s"},     {"--resolution", "40,50,60"},
    {"--cell-size", "0.125"},       {"--align", "pca"},          {"--lipschitz", "3"},
    {"--min-component", "0.2"},     {"--threads", "1"},          {"--tiles", "3"},            {"--memory-limit", "2G"},
    {"--normal-method", "jet"},     {"--k", "16"},               {"--orient", "cgal-mst"},
    {"--viewpoint", "1,2,3"},       {"--rbf-kernel", "thin-plate"}, {"--rbf-accuracy", "0.5s"},
    {"--rbf-centres", "1000"},      {"--mpu-tolerance", "0.1s"}, {"--mpu-sharp-angle", "40"},
    {"--wider-radii", "1.5"},
};

Arguments parse(const std::vector<std::string>& words) {
  std::vector<std::string> storage = words;
  std::vector<char*> argv;
  for (std::string& w : storage) argv.push_back(w.data());
  return Arguments("reconstruct", int(argv.size()), argv.data(), run_value_options(), run_flags());
}

// What the option needs beside itself to apply: the estimator's options
// apply only where normals are estimated, the RBF's only to the rbf method.
std::vector<std::string> with_context(const Run_option& o, std::vector<std::string> words) {
  if (o.stage == Stage::normals && std::string(o.flag) != "--estimate-normals") words.push_back("--estimate-normals");
  if (std::string(o.flag).rfind("--rbf-", 0) == 0) words.insert(words.end(), {"--method", "rbf"});
  if (std::string(o.flag).rfind("--mpu-", 0) == 0) words.insert(words.end(), {"--method", "mpu"});
  return words;
}

}  // namespace

TEST(RunOptions, EveryOptionHasAnExampleHere) {
  for (const Run_option& o : run_options())
    if (*o.flag && o.argument) EXPECT_TRUE(example_values.count(o.flag)) << o.flag;
}

TEST(RunOptions, EachOptionChangesItsOwnStageAndReadsBack) {
  const Run_parameters defaults = parse_run_parameters(parse({}));
  for (const Run_option& o : run_options()) {
    if (!*o.flag) continue;
    std::vector<std::string> words{o.flag};
    if (o.argument) words.push_back(example_values.at(o.flag));
    const std::vector<std::string> base = with_context(o, {});
    const Run_parameters before = parse_run_parameters(parse(base));
    const Run_parameters after = parse_run_parameters(parse(with_context(o, words)));
    EXPECT_NE(o.value(before), o.value(after)) << o.flag << " did not change its value";
    const int expected = o.stage == Stage::none ? stage_count : int(o.stage);
    EXPECT_EQ(first_changed_stage(before, after), expected) << o.flag;
    if (o.argument) {
      // The value text given back on the command line gives the same value.
      const Run_parameters again = parse_run_parameters(parse(with_context(o, {o.flag, o.value(after)})));
      EXPECT_EQ(o.value(again), o.value(after)) << o.flag;
    }
  }
  EXPECT_EQ(first_changed_stage(defaults, defaults), stage_count);
}

TEST(RunOptions, AGivenRadiusOrEpsilonIsUsedAsGiven) {
  const Run_parameters p = parse_run_parameters(parse({"--radius", "8s", "--epsilon", "0.02d"}));
  EXPECT_EQ(p.reconstruction.mls.noise_radius, 0);
  EXPECT_EQ(p.reconstruction.mls.max_epsilon_radius, 0);
  EXPECT_EQ(p.reconstruction.mls.radius.value, 8);
  EXPECT_TRUE(p.reconstruction.wider_radii.empty()) << "a given radius is fitted alone";
  const Run_parameters both = parse_run_parameters(parse({"--radius", "8s", "--wider-radii", "1.25,1.5"}));
  EXPECT_EQ(both.reconstruction.wider_radii, (std::vector<double>{1.25, 1.5}));
  EXPECT_TRUE(parse_run_parameters(parse({"--wider-radii", "none"})).reconstruction.wider_radii.empty());
}

TEST(RunOptions, UnderPoissonTheFitsOptionsDoNotApply) {
  Run_parameters a = parse_run_parameters(parse({"--method", "poisson"}));
  Run_parameters b = parse_run_parameters(parse({"--method", "poisson", "--degree", "1", "--resolution", "64"}));
  EXPECT_EQ(first_changed_stage(a, b), stage_count);
  b = parse_run_parameters(parse({"--method", "apss"}));
  EXPECT_EQ(first_changed_stage(a, b), int(Stage::fit));
}

TEST(RunOptions, TheHelpAndTheReportNameEveryOption) {
  const std::string help = run_options_help();
  for (const Run_option& o : run_options()) {
    if (!*o.flag) continue;
    EXPECT_NE(help.find(std::string("  ") + o.flag), std::string::npos) << o.flag;
    // In the context where it applies, as the report writes only those.
    const Run_parameters p = parse_run_parameters(parse(with_context(o, {})));
    const std::string json = run_options_json(p, 4);
    EXPECT_NE(json.find("\"" + std::string(o.flag + 2) + "\": \"" + o.value(p) + "\""), std::string::npos) << o.flag;
  }
  for (const char* line_start : {"function:\n", "grid:\n", "input:\n", "mesh:\n", "normals:\n"})
    EXPECT_NE(help.find(line_start), std::string::npos) << line_start;
}

TEST(RunOptions, BadValuesAndCombinationsAreRefused) {
  EXPECT_THROW(parse_run_parameters(parse({"--orient", "viewpoint"})), Error);  // no --viewpoint
  EXPECT_THROW(parse_run_parameters(parse({"--viewpoint", "1,2"})), Error);
  EXPECT_THROW(parse_run_parameters(parse({"--cell-size", "-1"})), Error);
  EXPECT_THROW(parse_run_parameters(parse({"--memory-limit", "0.5"})), Error);
  EXPECT_THROW(parse_run_parameters(parse({"--tiles", "0"})), Error);
  EXPECT_THROW(parse_run_parameters(parse({"--degree", "two"})), Error);
  EXPECT_THROW(parse_run_parameters(parse({"--method", "marching"})), Error);
  for (const char* factors : {"0.8", "1.5,1.2", "1.5,", "x", ""})
    EXPECT_THROW(parse_run_parameters(parse({"--wider-radii", factors})), Error) << factors;
}

TEST(RunOptions, TheNormalEstimatorsOptionsTakeTheirCommandsName) {
  std::vector<std::string> storage{"--method", "jet", "--k", "20"};
  std::vector<char*> argv;
  for (std::string& w : storage) argv.push_back(w.data());
  const std::set<std::string> values = normal_value_options("--method");
  EXPECT_TRUE(values.count("--method") && values.count("--k") && !values.count("--normal-method"));
  const Arguments args("normals", int(argv.size()), argv.data(), values, {});
  const Normal_estimation_options o = parse_normal_options(args, "--method");
  EXPECT_EQ(o.method, Normal_estimation_options::Method::jet);
  EXPECT_EQ(o.k, 20);
  EXPECT_NE(normal_options_help("--method").find("  --method M"), std::string::npos);
}
