// `graspd describe` and `graspd normals` as a user runs them: output formats, exit codes and
// error messages of the real binary.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "../common/file_text.h"
#include "graspd_command.h"

namespace {

const std::string kMilk = GRASPD_DATA_DIR "/clouds/milk.pcd";
const std::string kScene = GRASPD_DATA_DIR "/clouds/milk_cartoon_all_small_clorox.pcd";

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// A mistyped flag is answered with the nearest one the command takes.
TEST(DescribeCli, AMistypedFlagSuggestsTheNearest) {
  const CommandResult r = graspd("describe " + kMilk + " --radus-m 0.03");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--radus-m: did you mean --radius-m?"), std::string::npos) << r.err;
  const CommandResult far = graspd("describe " + kMilk + " --completely-unknown 1");
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
}

TEST(DescribeCli, CsvRowsPerPointAndAngle) {
  const CommandResult r =
      graspd("describe " + kMilk + " --index 0 --index 7 --angle-deg 0 --angle-deg 45");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = lines(r.out);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].rfind("index,angle_deg,v0,v1,", 0), 0u);
  EXPECT_NE(rows[0].find(",v71"), std::string::npos);
  EXPECT_EQ(rows[1].rfind("0,0,", 0), 0u);
  EXPECT_EQ(rows[2].rfind("0,45,", 0), 0u);
  EXPECT_EQ(rows[3].rfind("7,0,", 0), 0u);
  EXPECT_EQ(std::count(rows[1].begin(), rows[1].end(), ','), 73);
  EXPECT_NE(r.err.find("13704 points"), std::string::npos) << r.err;
  // Both list forms, as in graspctl: comma-separated or repeated.
  const CommandResult listed = graspd("describe " + kMilk + " --index 0,7 --angle-deg 0,45");
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_EQ(listed.out, r.out);
}

TEST(DescribeCli, JsonAndNpyOutputs) {
  const CommandResult json =
      graspd("describe " + kMilk + " --preset schulz2017-label --index 3 --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto doc = nlohmann::json::parse(json.out);
  EXPECT_EQ(doc["dim"], 32);
  EXPECT_EQ(doc["descriptors"][0]["index"], 3);
  EXPECT_EQ(doc["descriptors"][0]["values"].size(), 32u);

  const std::string npy = testing::TempDir() + "/milk.npy";
  const CommandResult r =
      graspd("describe " + kMilk + " --format npy --out " + npy + " --radius 0.02");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream file(npy, std::ios::binary | std::ios::ate);
  EXPECT_EQ(static_cast<std::size_t>(file.tellg()), 128u + 13704u * 72u * 4u);
}

// stdout of `python3 SCRIPT ARG` (Debian's, with NumPy).
std::string python_output(const std::string& script, const std::string& arg) {
  const std::string path = testing::TempDir() + "/check_" + std::to_string(getpid()) + ".py";
  std::ofstream(path) << script;
  std::string out;
  if (FILE* pipe = popen((std::string(GRASPD_PYTHON) + " " + path + " " + arg).c_str(), "r")) {
    char buffer[4096];
    for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
    pclose(pipe);
  }
  return out;
}

// A descriptor file says what it holds: .npz and .json carry the parameters (and .npz each
// row's point, angle and status); .npy and .csv get them in FILE.json beside them. NumPy reads
// the .npz, and its rows are those of the JSON output.
TEST(DescribeCli, FilesSayWhatTheyHold) {
  const std::string base = testing::TempDir() + "/holds_" + std::to_string(getpid());
  const std::string args = "describe " + kMilk + " --index 3,9 --angle-deg 0,90 --bands 4";
  const CommandResult json_run = graspd(args + " --format json");
  ASSERT_EQ(json_run.exit_code, 0) << json_run.err;
  const auto doc = nlohmann::json::parse(json_run.out);
  EXPECT_EQ(doc["parameters"]["preset"], "schulz2017-grasp");
  EXPECT_EQ(doc["parameters"]["dch"]["band_count"], 4);
  EXPECT_EQ(doc["parameters"]["dch"]["radius_m"], 0.03);
  EXPECT_EQ(doc["parameters"]["dch"]["band_shape"], "half_line");
  EXPECT_EQ(doc["parameters"]["source"]["cloud"], kMilk);
  EXPECT_FALSE(doc["parameters"]["graspd_version"].get<std::string>().empty());

  ASSERT_EQ(graspd(args + " --out " + base + ".npz").exit_code, 0);
  const std::string read = R"(import json, sys, numpy as np
z = np.load(sys.argv[1])
p = json.loads(z["parameters"].item())
print(json.dumps({"files": sorted(z.files), "shape": list(z["descriptors"].shape),
                  "index": z["index"].tolist(), "angle_deg": z["angle_deg"].tolist(),
                  "status": [z["status_names"][s].decode() for s in z["status"]],
                  "values": z["descriptors"].tolist(), "parameters": p}))
)";
  const std::string printed = python_output(read, base + ".npz");
  ASSERT_FALSE(printed.empty()) << "NumPy could not read the .npz";
  const auto npz = nlohmann::json::parse(printed);
  EXPECT_EQ(npz["files"], nlohmann::json({"angle_deg", "descriptors", "index", "parameters",
                                          "status", "status_names"}));
  EXPECT_EQ(npz["shape"], nlohmann::json({4, 36}));
  EXPECT_EQ(npz["index"], nlohmann::json({3, 3, 9, 9}));
  EXPECT_EQ(npz["angle_deg"], nlohmann::json({0.0, 90.0, 0.0, 90.0}));
  EXPECT_EQ(npz["status"], nlohmann::json({"ok", "ok", "ok", "ok"}));
  EXPECT_EQ(npz["parameters"], doc["parameters"]);
  for (std::size_t q = 0; q < 4; ++q)
    for (std::size_t v = 0; v < 36; ++v)
      EXPECT_EQ(npz["values"][q][v].get<float>(), doc["descriptors"][q]["values"][v].get<float>())
          << q << "," << v;
  // The same run writes the same bytes.
  const std::string first = graspd::test::file_text(base + ".npz");
  ASSERT_EQ(graspd(args + " --out " + base + ".npz").exit_code, 0);
  EXPECT_EQ(graspd::test::file_text(base + ".npz"), first);

  for (const char* ext : {".npy", ".csv"}) {
    const CommandResult r = graspd(args + " --out " + base + ext);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find(base + ext + ".json"), std::string::npos) << r.err;
    const auto sidecar = nlohmann::json::parse(graspd::test::file_text(base + ext + ".json"));
    EXPECT_EQ(sidecar["file"], "holds_" + std::to_string(getpid()) + ext);
    EXPECT_EQ(sidecar["shape"], nlohmann::json({4, 36}));
    EXPECT_EQ(sidecar["index"], npz["index"]);
    EXPECT_EQ(sidecar["angle_deg"], npz["angle_deg"]);
    EXPECT_EQ(sidecar["status"], npz["status"]);
    EXPECT_EQ(sidecar["parameters"], doc["parameters"]);
    std::filesystem::remove(base + ext);
    std::filesystem::remove(base + ext + ".json");
  }
  std::filesystem::remove(base + ".npz");
}

// --out's extension names the format; --format may repeat it but not contradict it.
TEST(DescribeCli, TheOutputFormatFollowsTheExtension) {
  const std::string base = testing::TempDir() + "/format_" + std::to_string(getpid());
  const std::string args = "describe " + kMilk + " --index 3,4 --out ";
  ASSERT_EQ(graspd(args + base + ".npy").exit_code, 0);
  EXPECT_EQ(graspd::test::file_text(base + ".npy").substr(0, 6), "\x93NUMPY");
  ASSERT_EQ(graspd(args + base + ".json").exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(graspd::test::file_text(base + ".json"))["count"], 2);
  ASSERT_EQ(graspd(args + base + ".csv --format csv").exit_code, 0);
  EXPECT_EQ(graspd::test::file_text(base + ".csv").substr(0, 16), "index,angle_deg,");
  // Another extension: CSV unless --format says otherwise.
  ASSERT_EQ(graspd(args + base + ".txt").exit_code, 0);
  EXPECT_EQ(graspd::test::file_text(base + ".txt").substr(0, 16), "index,angle_deg,");
  ASSERT_EQ(graspd(args + base + ".dat --format npy").exit_code, 0);
  EXPECT_EQ(graspd::test::file_text(base + ".dat").substr(0, 6), "\x93NUMPY");

  std::filesystem::remove(base + "_wrong.npy");
  const CommandResult wrong = graspd(args + base + "_wrong.npy --format csv");
  EXPECT_EQ(wrong.exit_code, 1);
  EXPECT_NE(wrong.err.find("--format csv, but --out"), std::string::npos) << wrong.err;
  EXPECT_FALSE(std::filesystem::exists(base + "_wrong.npy"));
  for (const char* ext : {".npy", ".json", ".csv", ".txt", ".dat"}) {
    std::filesystem::remove(base + ext);
    std::filesystem::remove(base + ext + ".json");  // the sidecars of .npy and csv
  }
}

TEST(DescribeCli, BaselinesThroughTheSameCommand) {
  for (const auto& [method, dim] : {std::pair{"shot", 352}, {"spin", 153}, {"fpfh", 33}}) {
    const CommandResult r =
        graspd("describe " + kMilk + " --method " + method + " --index 100 --radius 0.02");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rows = lines(r.out);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(std::count(rows[1].begin(), rows[1].end(), ','), dim + 1) << method;
  }
}

TEST(DescribeCli, StoredNormalsGiveTheSameDescriptorsAsEstimatingThem) {
  const std::string with_normals = testing::TempDir() + "/milk_normals.pcd";
  const CommandResult n = graspd("normals " + kMilk + " --out " + with_normals);
  ASSERT_EQ(n.exit_code, 0) << n.err;
  const CommandResult estimated = graspd("describe " + kMilk + " --normals estimate --threads 1");
  const CommandResult stored = graspd("describe " + with_normals + " --normals file --threads 2");
  ASSERT_EQ(estimated.exit_code, 0);
  ASSERT_EQ(stored.exit_code, 0) << stored.err;
  EXPECT_EQ(estimated.out, stored.out);  // also: 1 thread == 2 threads, byte for byte
  EXPECT_NE(stored.err.find("normals: from the file"), std::string::npos);
}

// `graspd normals` on a Kinect frame keeps its 640 × 480 shape and its colours, so an index
// names the same pixel in the input and the output.
TEST(DescribeCli, NormalsKeepAKinectFramesShapeAndColours) {
  const std::string out =
      testing::TempDir() + "/scene_normals_" + std::to_string(getpid()) + ".pcd";
  const CommandResult n = graspd("normals " + kScene + " --out " + out);
  ASSERT_EQ(n.exit_code, 0) << n.err;
  const std::string text = graspd::test::file_text(out);
  const std::string header = text.substr(0, text.find("DATA"));
  EXPECT_NE(header.find("FIELDS x y z normal_x normal_y normal_z rgba\n"), std::string::npos)
      << header;
  EXPECT_NE(header.find("WIDTH 640\nHEIGHT 480\n"), std::string::npos) << header;
  EXPECT_NE(header.find("POINTS 307200\n"), std::string::npos) << header;
  const std::string args = " --index 153920 --angle-deg 0,90 --threads 2";
  const CommandResult original = graspd("describe " + kScene + args);
  const CommandResult stored = graspd("describe " + out + " --normals file" + args);
  ASSERT_EQ(original.exit_code, 0) << original.err;
  ASSERT_EQ(stored.exit_code, 0) << stored.err;
  EXPECT_EQ(stored.out, original.out);
}

// A flat 15 × 15 patch (`spacing` apart, 2 mm by default) with stored normals, as PCL writes
// it: `nan_normals` get NaN, `broken` gets a normal of length 2.
std::string patch_pcd(const std::string& name, std::initializer_list<int> nan_normals,
                      int broken = -1, double spacing = 0.002) {
  const std::string path =
      testing::TempDir() + "/" + name + "_" + std::to_string(getpid()) + ".pcd";
  std::ofstream out(path);
  out << "VERSION .7\nFIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\n"
         "TYPE F F F F F F\nCOUNT 1 1 1 1 1 1\nWIDTH 225\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
         "POINTS 225\nDATA ascii\n";
  for (int i = 0; i < 225; ++i) {
    out << spacing * (i % 15) << ' ' << spacing * (i / 15) << " 0 ";
    if (std::find(nan_normals.begin(), nan_normals.end(), i) != nan_normals.end())
      out << "nan nan nan\n";
    else
      out << "0 0 " << (i == broken ? 2 : 1) << '\n';
  }
  return path;
}

// PCL marks a normal it could not estimate with NaN: graspd uses the stored normals, and those
// points' descriptors are invalid_normal, counted.
TEST(DescribeCli, StoredNaNNormalsGiveInvalidNormalDescriptors) {
  const std::string gappy = patch_pcd("gappy", {3, 10});
  for (const std::string source : {"file", "auto"}) {
    const CommandResult r = graspd("describe " + gappy + " --normals " + source +
                                   " --index 3,4,10 --angle-deg 0 --radius 0.01");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rows = lines(r.out);
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_NE(rows[1].find(",nan"), std::string::npos) << rows[1];
    EXPECT_EQ(rows[2].find("nan"), std::string::npos) << rows[2];
    EXPECT_NE(rows[3].find(",nan"), std::string::npos) << rows[3];
    EXPECT_NE(r.err.find("normals: from the file (2 NaN"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("invalid: 2 of 3, 2 invalid_normal"), std::string::npos) << r.err;
  }
  const CommandResult broken =
      graspd("describe " + patch_pcd("broken", {3}, 5) + " --normals file");
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_NE(broken.err.find("1 points have infinite or non-unit normals, the first point 5 "
                            "(file index 5) with (0, 0, 2)"),
            std::string::npos)
      << broken.err;
}

// The same patch in millimetres: descriptors still come out, but the neighbour counts are
// shown and the misfit of a radius in metres is said plainly.
TEST(DescribeCli, ACloudInMillimetresIsFlagged) {
  const std::string args = " --normals file --index 112 --radius 0.005";
  const CommandResult metres = graspd("describe " + patch_pcd("metres", {}) + args);
  ASSERT_EQ(metres.exit_code, 0) << metres.err;
  EXPECT_NE(metres.err.find("neighbours within 0.005 m: median 21 "), std::string::npos)
      << metres.err;
  EXPECT_EQ(metres.err.find("warning"), std::string::npos) << metres.err;
  const CommandResult mm = graspd("describe " + patch_pcd("mm", {}, -1, 2.0) + args);
  ASSERT_EQ(mm.exit_code, 0) << mm.err;
  EXPECT_NE(mm.err.find("neighbours within 0.005 m: median 1 "), std::string::npos) << mm.err;
  EXPECT_NE(mm.err.find("warning: the radius 0.005 m gathers a median of 1 neighbours"),
            std::string::npos)
      << mm.err;
  EXPECT_NE(mm.err.find("is the file in millimetres?"), std::string::npos) << mm.err;
}

TEST(DescribeCli, SummaryPrintsTheBandTable) {
  const CommandResult r = graspd("describe " + kMilk + " --summary --radius 0.02");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("mean histogram per band"), std::string::npos) << r.out;
  EXPECT_EQ(lines(r.out).size(), 10u);  // title, header, 8 bands
  EXPECT_NE(r.err.find("per second"), std::string::npos);
}

TEST(DescribeCli, ErrorsAreClearAndNonZero) {
  CommandResult r = graspd("describe /nonexistent.pcd");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;

  r = graspd("describe " + kMilk + " --normals file");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("has no normal_x"), std::string::npos) << r.err;

  r = graspd("describe " + kScene + " --index 0");  // pixel 0 of the Kinect frame has no depth
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--index 0 is not a valid point"), std::string::npos) << r.err;

  r = graspd("describe " + kMilk + " --index 999999");  // milk.pcd has no NaN points to blame
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--index 999999 is beyond the file, whose points are numbered 0 to 13703"),
            std::string::npos)
      << r.err;

  // Flags that would be ignored silently are usage errors.
  r = graspd("describe " + kMilk + " --summary --out x.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out excludes --summary"), std::string::npos) << r.err;
  r = graspd("describe " + kMilk + " --method shot --frame lrf --index 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--frame: is a DCH parameter, and --method shot would ignore it"),
            std::string::npos)
      << r.err;
  r = graspd("describe " + kMilk + " --method fpfh --index 1 --angle-deg 0,90");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("fpfh is rotation invariant, so the 2 roll angles give identical rows"),
            std::string::npos)
      << r.err;

  r = graspd("describe " + kMilk + " --frame effector");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--effector-z"), std::string::npos) << r.err;

  r = graspd("describe " + kMilk + " --radius -1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("radius"), std::string::npos) << r.err;

  r = graspd("describe " + kMilk + " --bands 0");
  EXPECT_NE(r.exit_code, 0);

  r = graspd("describe " + kMilk + " --method sift");
  EXPECT_NE(r.exit_code, 0);

  r = graspd("describe " + kMilk + " --out /nonexistent/dir/x.csv --index 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;
}

TEST(CaptureCli, SensesAStockObjectForDescribe) {
  const std::string pcd = testing::TempDir() + "/can_" + std::to_string(getpid()) + ".pcd";
  const CommandResult capture =
      graspd("capture --object can --noise --seed 3 --width 320 --height 240 --out " + pcd);
  ASSERT_EQ(capture.exit_code, 0) << capture.err;
  EXPECT_NE(capture.err.find("on the table"), std::string::npos) << capture.err;
  const CommandResult describe = graspd("describe " + pcd + " --summary --radius 0.02");
  ASSERT_EQ(describe.exit_code, 0) << describe.err;
  EXPECT_NE(describe.err.find("76800 in the file"), std::string::npos) << describe.err;

  const CommandResult unknown = graspd("capture --object teapot --out " + pcd);
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("drill"), std::string::npos) << unknown.err;
  const CommandResult nowhere =
      graspd("capture --object drill --objects-dir /nonexistent --out " + pcd);
  EXPECT_EQ(nowhere.exit_code, 1);
  EXPECT_NE(nowhere.err.find("stock object 'drill' is not in the objects folder '/nonexistent' "
                             "(no cordless_drill there; the folder does not exist)"),
            std::string::npos)
      << nowhere.err;
  const CommandResult blind =
      graspd("capture --object can --camera 0,0,5 --look-at 1,0,6 --out " + pcd);
  EXPECT_EQ(blind.exit_code, 1);
  EXPECT_NE(blind.err.find("sees nothing"), std::string::npos) << blind.err;
}

}  // namespace

namespace {

TEST(SweepCli, RecordsEveryAttemptAndPrintsTheTable) {
  const std::string out = testing::TempDir() + "/sweep_" + std::to_string(getpid()) + ".jsonl";
  const CommandResult r =
      graspd("sweep --object can --points 2 --angle-deg 0,90 --threads 2 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("success"), std::string::npos) << r.out;
  std::ifstream in(out);
  std::vector<nlohmann::json> records;
  for (std::string line; std::getline(in, line);) records.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(records.size(), 4u);
  for (const auto& record : records) {
    EXPECT_EQ(record["object"], "coke_can");
    EXPECT_TRUE(record.contains("point") && record.contains("normal") &&
                record.contains("roll_deg"));
    EXPECT_TRUE(record["outcome"] == "success" || record["outcome"] == "failed" ||
                record["outcome"] == "unfeasible");
    EXPECT_EQ(record["physics"]["solver_iterations"], 20);  // the defaults
    EXPECT_EQ(record["physics"]["finger_rotation_locked"], true);
  }
  // Objects, like every list, are comma-separated, repeated, or both.
  const std::string two = out + ".two";
  const CommandResult listed =
      graspd("sweep --object can,hammer --points 1 --angle-deg 0 --threads 2 --out " + two);
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  std::set<std::string> objects;
  std::ifstream two_in(two);
  for (std::string line; std::getline(two_in, line);)
    objects.insert(nlohmann::json::parse(line)["object"].get<std::string>());
  EXPECT_EQ(objects, (std::set<std::string>{"coke_can", "hammer"}));
  // Lists are CLI11 delimited options: a bad item is a usage error naming it.
  const CommandResult bad = graspd("sweep --object can --angle-deg 10,abc");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("'abc' is not a number"), std::string::npos) << bad.err;
  // A set and a list of degrees have their own flags: --angles, which meant both, says so.
  const CommandResult both = graspd("sweep --object can --angle-set 5 --angle-deg 4");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("--angle-set excludes --angle-deg"), std::string::npos) << both.err;
  const CommandResult retired = graspd("sweep --object can --angles 4");
  EXPECT_EQ(retired.exit_code, 2);
  EXPECT_NE(retired.err.find("--angle-set 4|5 names one of the paper's roll sets, --angle-deg A,B "
                             "lists degrees"),
            std::string::npos)
      << retired.err;
  const CommandResult nan_pose = graspd("sweep --object can --pose 0,nan,0");
  EXPECT_EQ(nan_pose.exit_code, 2);
  EXPECT_NE(nan_pose.err.find("must be finite"), std::string::npos) << nan_pose.err;
  const CommandResult short_pose = graspd("sweep --object can --pose 0,0");
  EXPECT_EQ(short_pose.exit_code, 1);
  EXPECT_NE(short_pose.err.find("ROLL,PITCH,YAW"), std::string::npos) << short_pose.err;
  const CommandResult none = graspd("sweep");
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("--paper"), std::string::npos) << none.err;
}

}  // namespace
