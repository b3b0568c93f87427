// test_graspctl.cpp — graspctl against the live server, and the conventions every binary keeps
// (version, usage exit codes, help, defaults and environment variables).
#include "methods_fixture.h"

namespace graspd::testing {
namespace {

using nlohmann::json;

TEST_F(Methods, Graspctl) {
  const std::string ctl = std::string(GRASPCTL_BINARY) + " --data-dir " + server->data_dir() + " ";
  auto [rc, out] = run_command(ctl + "info");
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("graspd 0.1.0"), std::string::npos) << out;
  std::tie(rc, out) = run_command(ctl + "--json health");
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(json::parse(out)["status"], "ok");
  std::tie(rc, out) = run_command(ctl + "discover");
  EXPECT_NE(out.find("descriptor.compute"), std::string::npos);
  std::tie(rc, out) = run_command(ctl + "--json object submit --model can");
  ASSERT_EQ(rc, 0) << out;
  const std::string id = json::parse(out)["id"];
  std::tie(rc, out) = run_command(ctl + "object submit --cylinder 0.03,0.1 --name tube");
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("tube"), std::string::npos);
  std::tie(rc, out) = run_command(ctl + "object list");
  EXPECT_NE(out.find("coke_can"), std::string::npos);
  std::tie(rc, out) = run_command(ctl + "--json capture " + id);
  ASSERT_EQ(rc, 0) << out;
  const std::string cloud = json::parse(out)["object"];
  // Rows labelled with their point and angle, as graspd describe writes them.
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 0,1 --angle-deg 0,90");
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 5) << out;
  EXPECT_EQ(out.rfind("index,angle_deg,v0,v1,", 0), 0u) << out;
  EXPECT_NE(out.find("\n1,90,"), std::string::npos) << out;
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 0 --points 1,2");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 4) << "one roll (0) by default";
  // A JSON file that says what it holds; any DCH parameter by its protocol name.
  const std::string rows = server->data_dir() + "/../graspctl_rows.json";
  std::tie(rc, out) = run_command(ctl + "describe " + cloud +
                                  " --points 3 --param band_count=4 --param band_shape=full_line "
                                  "--param axis=[0,0,1] --out " +
                                  rows);
  ASSERT_EQ(rc, 0) << out;
  std::ifstream rows_file(rows);
  const json doc = json::parse(rows_file);
  EXPECT_EQ(doc["dim"], 36);
  EXPECT_EQ(doc["descriptors"][0]["index"], 3);
  EXPECT_EQ(doc["parameters"]["dch"]["band_shape"], "full_line");
  EXPECT_EQ(doc["parameters"]["dch"]["axis"], json({0.0, 0.0, 1.0}));
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 3 --param bands=4 2>&1");
  EXPECT_EQ(rc, 1) << out;  // the server names what it does not know
  EXPECT_NE(out.find("bands"), std::string::npos) << out;
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 3 --out x.npz 2>&1");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("--output"), std::string::npos) << out;
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 3 --output rows.npz");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_TRUE(std::filesystem::exists(server->data_dir() + "/rows.npz")) << out;
  // Bad lists are usage errors (2), before any connection.
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 0,x 2>&1");
  EXPECT_EQ(rc, 2) << out;
  std::tie(rc, out) = run_command(ctl + "sweep --object " + id + " --pose 0,0 2>&1");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("ROLL,PITCH,YAW"), std::string::npos) << out;
  std::tie(rc, out) = run_command(ctl + "--json sweep --object " + id +
                                  " --points 2 --pose 0,0,0 --angle-deg 0,90 --follow");
  ASSERT_EQ(rc, 0) << out;
  const json job = json::parse(out);
  EXPECT_EQ(job["state"], "succeeded");
  const std::string job_id = job["job"];
  std::tie(rc, out) = run_command(ctl + "job status " + job_id);
  EXPECT_NE(out.find("succeeded"), std::string::npos);
  std::tie(rc, out) = run_command(ctl + "job list");
  EXPECT_NE(out.find(job_id), std::string::npos);
  std::tie(rc, out) = run_command(ctl + "job results " + job_id);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 4);
  std::tie(rc, out) = run_command(ctl + "call job.status '{\"job\":\"" + job_id + "\"}'");
  EXPECT_EQ(json::parse(out)["done"], 4);
  std::tie(rc, out) = run_command(ctl + "job cancel " + job_id);
  EXPECT_EQ(rc, 0);
  std::tie(rc, out) = run_command(ctl + "object delete " + id + " 2>&1");
  EXPECT_EQ(rc, 0) << out;
  // Exit codes: a server error is 1, a usage error 2, no server 3.
  EXPECT_EQ(run_command(ctl + "object get obj-999 2>/dev/null").first, 1);
  EXPECT_EQ(run_command(ctl + "object frobnicate 2>/dev/null").first, 2);
  EXPECT_EQ(
      run_command(std::string(GRASPCTL_BINARY) + " --connect 127.0.0.1:1 info 2>/dev/null").first,
      3);
}

// Every binary names its version, and a bad flag is a usage error (exit 2) in each.
TEST(Binaries, EveryOneHasVersionAndUsageExitCodes) {
  for (const auto& [binary, name] : {std::pair<std::string, std::string>{GRASPD_BINARY, "graspd"},
                                     {GRASPCTL_BINARY, "graspctl"},
                                     {GRASPD_LOAD_BINARY, "graspd-load"}}) {
    const auto [rc, out] = run_command(binary + " --version");
    EXPECT_EQ(rc, 0) << name;
    EXPECT_EQ(out.rfind(name + " ", 0), 0u) << out;
    EXPECT_EQ(run_command(binary + " --no-such-flag 2>/dev/null").first, 2) << name;
  }
}

// The command-line conventions every binary keeps: help lists the commands, an unknown command
// is a usage error that lists them, --help shows defaults, graspctl's options also come after
// the command, a thread count has a sane range, and every serve flag has its GRASPD_ variable.
TEST(Binaries, HelpDefaultsAndEnvironmentFollowOneConvention) {
  const std::string graspd = GRASPD_BINARY, graspctl = GRASPCTL_BINARY;
  for (const std::string& binary : {graspd, graspctl}) {
    const auto [rc, out] = run_command(binary + " help");
    EXPECT_EQ(rc, 0) << binary;
    EXPECT_NE(out.find("describe"), std::string::npos) << out;
  }
  auto [rc, out] = run_command(graspd + " frobnicate 2>&1");
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("unknown command 'frobnicate'"), std::string::npos) << out;
  EXPECT_NE(out.find("experiment"), std::string::npos) << out;
  std::tie(rc, out) = run_command(graspd + " describe --help");
  EXPECT_NE(out.find("--preset TEXT:{schulz2017-grasp,schulz2017-label}=schulz2017-grasp"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("--radius-m,--radius FLOAT:0.0001…1=the preset's"), std::string::npos) << out;
  std::tie(rc, out) = run_command(graspd + " describe x.pcd --threads 5000 2>&1");
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("must be 0 (every core) or a thread count from 1 to 1024, got '5000'"),
            std::string::npos)
      << out;
  // After the command: reaches the (absent) server, so no usage error (exit 3, not 2).
  EXPECT_EQ(run_command(graspctl + " info --json --connect 127.0.0.1:1 2>/dev/null").first, 3);
  std::tie(rc, out) = run_command(graspd + " serve --help");
  std::istringstream lines(out);
  int flags = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto at = line.find("  --");
    if (at != 0 || line.find("--help") != std::string::npos) continue;
    ++flags;
    EXPECT_NE(line.find("(Env:GRASPD_"), std::string::npos) << line;
  }
  EXPECT_GE(flags, 20);
  EXPECT_NE(out.find("(Env:GRASPD_MAX_POINTS)"), std::string::npos) << out;
  EXPECT_NE(out.find("(Env:GRASPD_NO_TCP)"), std::string::npos) << out;
}

}  // namespace
}  // namespace graspd::testing
