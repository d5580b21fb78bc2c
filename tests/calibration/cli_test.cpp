#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fiberdem/calibration/cli.hpp"

namespace fc = fiberdem::calibration;
namespace fs = std::filesystem;

namespace {

// kappa from 30 points with 5 % noise: within 4 of its reported standard
// errors (a false alarm at ~6e-5 for a correct fit).
constexpr double kKappaStdErrors = 4.0;
// Noise-free synthetic data: the fit returns beta_c to 1e-6 relative (the
// recovery figure the kappa fit is held to, kappa_fit_test.cpp).
constexpr double kNoiseFreeRecovery = 1e-6;

// A fresh directory per test (ctest may run tests in parallel).
std::string test_dir() {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(FIBERDEM_CALIB_TEST_TMP) /
                     (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

struct Run {
  int code;
  std::string err;
};

Run run(const std::vector<std::string>& args) {
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const int code = fc::calibrate_main(args);
  testing::internal::GetCapturedStdout();
  return {code, testing::internal::GetCapturedStderr()};
}

std::vector<std::string> kappa_args(const std::string& data, const std::string& out) {
  return {"kappa",  "--data",    data,  "--radius", "0.01", "--youngs",
          "6.35e6", "--poisson", "0.3", "--out",    out,    "--no-plot"};
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(CalibrateCli, BadKappaInputGivesFileLineAndExitCode2) {
  const auto dir = test_dir();
  struct Case {
    std::string name, text, expect;
  };
  const std::vector<Case> cases = {
      {"missing_column.csv", "# c\noverlap_m,force\n1e-4,1\n2e-4,2\n",
       ":2: missing column 'force_N'"},
      {"non_numeric.csv", "overlap_m,force_N\n1e-4,1\n2e-4,abc\n", ":3: column 'force_N': 'abc'"},
      {"negative_overlap.csv", "overlap_m,force_N\n1e-4,1\n-2e-4,2\n3e-4,3\n",
       ":3: overlap_m = -0.0002: must be >= 0"},
      {"too_few.csv", "# one point, one parameter\noverlap_m,force_N\n1e-4,1\n",
       ":3: only 1 data points"},
      {"all_zero.csv", "overlap_m,force_N\n1e-4,0\n2e-4,0\n3e-4,0\n",
       ":2-4: all force_N values are zero"},
      {"bad_std.csv", "overlap_m,force_N,force_std_N\n1e-4,1,0.1\n2e-4,2,0\n",
       ":3: force_std_N = 0: must be > 0"},
      {"ragged.csv", "overlap_m,force_N\n1e-4,1\n2e-4\n", ":3: expected 2 cells"},
  };
  for (const auto& c : cases) {
    const auto path = write(dir, c.name, c.text);
    const auto r = run(kappa_args(path, dir + "/out"));
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(path + c.expect), std::string::npos) << c.name << ": " << r.err;
  }
  const auto r = run(kappa_args(dir + "/does_not_exist.csv", dir + "/out"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;
}

TEST(CalibrateCli, BadOptionsGiveExitCode2) {
  const auto dir = test_dir();
  const auto data = write(dir, "d.csv", "overlap_m,force_N\n1e-4,1\n2e-4,3\n3e-4,5\n");
  EXPECT_EQ(run({"kappa", "--data", data}).code, 2);  // --radius etc. missing
  EXPECT_EQ(run({"nonsense"}).code, 2);
  EXPECT_EQ(run({}).code, 2);
  auto args = kappa_args(data, dir + "/out");
  args.insert(args.end(), {"--loss", "l1"});
  EXPECT_EQ(run(args).code, 2);
  args = kappa_args(data, dir + "/out");
  args.insert(args.end(), {"--angle", "10"});  // below 18 deg without --contact-length
  auto r = run(args);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--contact-length"), std::string::npos) << r.err;
  args = kappa_args(data, dir + "/out");
  args.push_back("--fit-modulus");
  r = run(args);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("product"), std::string::npos) << r.err;
  EXPECT_EQ(run({"--help"}).code, 0);
}

TEST(CalibrateCli, SynthThenFitKappaWritesResultJson) {
  const auto dir = test_dir();
  const auto data = dir + "/k.csv";
  ASSERT_EQ(run({"synth", "kappa", "--kappa", "2.5", "--radius", "0.01", "--youngs", "6.35e6",
                 "--poisson", "0.3", "--noise", "0.05", "--seed", "4", "--out", data})
                .code,
            0);
  std::ifstream in(data);
  std::string first;
  std::getline(in, first);
  EXPECT_NE(first.find("SYNTHETIC"), std::string::npos) << first;
  const auto r = run(kappa_args(data, dir + "/out"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = read_json(dir + "/out/result.json");
  for (const char* key : {"kappa", "kappa_std", "kappa_ci95", "rms_residual_N", "n_points"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["n_points"].get<int>(), 30);
  const double lo = j["kappa_ci95"][0].get<double>();
  const double hi = j["kappa_ci95"][1].get<double>();
  EXPECT_LT(lo, j["kappa"].get<double>());
  EXPECT_GT(hi, j["kappa"].get<double>());
  EXPECT_NEAR(j["kappa"].get<double>(), 2.5, kKappaStdErrors * j["kappa_std"].get<double>());
  auto trunc = kappa_args(data, dir + "/out_trunc");
  trunc.insert(trunc.end(), {"--max-overlap", "1.01e-3"});  // 30 points to 2 mm: 15 kept
  ASSERT_EQ(run(trunc).code, 0);
  EXPECT_EQ(read_json(dir + "/out_trunc/result.json")["n_points"].get<int>(), 15);
  trunc.back() = "1e-5";  // no point left
  EXPECT_EQ(run(trunc).code, 2);
  EXPECT_TRUE(fs::exists(dir + "/out/fit.csv"));
  EXPECT_TRUE(fs::exists(dir + "/out/model.csv"));
  EXPECT_FALSE(fs::exists(dir + "/out/fit.png"));  // --no-plot
}

TEST(CalibrateCli, SynthThenFitDamping) {
  const auto dir = test_dir();
  const auto data = dir + "/e.csv";
  ASSERT_EQ(run({"synth", "damping", "--beta", "0.05", "--out", data}).code, 0);
  const auto r =
      run({"damping", "--data", data, "--out", dir + "/out", "--no-plot", "--diff", "ridders"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = read_json(dir + "/out/result.json");
  EXPECT_NEAR(j["beta_c"].get<double>(), 0.05, kNoiseFreeRecovery * 0.05);  // noise-free
  EXPECT_GT(j["forward_simulations"].get<int>(), 0);
  const auto bad = write(dir, "bad.csv", "impact_speed_m_s,e\n0.1,0.9\n0.2,0.9\n");
  const auto rb = run({"damping", "--data", bad, "--no-plot", "--out", dir + "/out2"});
  EXPECT_EQ(rb.code, 2);
  EXPECT_NE(rb.err.find(bad + ":1: missing column 'restitution'"), std::string::npos) << rb.err;
}

TEST(CalibrateCli, WritesPlotWhenPythonIsAvailable) {
  if (!fs::exists(FIBERDEM_PYTHON)) GTEST_SKIP() << "no python3 at " << FIBERDEM_PYTHON;
  const auto dir = test_dir();
  const auto data = dir + "/k.csv";
  ASSERT_EQ(run({"synth", "kappa", "--radius", "0.01", "--youngs", "6.35e6", "--poisson", "0.3",
                 "--noise", "0.05", "--out", data})
                .code,
            0);
  auto args = kappa_args(data, dir + "/out");
  args.pop_back();  // drop --no-plot
  const auto r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  if (r.err.find("warning") != std::string::npos) GTEST_SKIP() << r.err;  // no matplotlib
  EXPECT_GT(fs::file_size(dir + "/out/fit.png"), 1000u);
}

// Issue 18: a data file's header says its axis angle (angle=45 of the
// generator, "# angle = 45" by hand); it is used without --angle, and a
// different --angle is refused rather than fitted (the 45-degree file fitted
// as 90 degrees gave kappa 4.09 for a truth of 2.5).
TEST(CalibrateCli, HeaderAngleIsUsedAndAConflictIsRefused) {
  const auto dir = test_dir();
  const std::string src = std::string(FIBERDEM_TEST_SOURCE_DIR) + "/data/calibration/kappa_skewed_45deg_synthetic.csv";
  auto with_flag = kappa_args(src, dir + "/flag");
  with_flag.insert(with_flag.end(), {"--angle", "45"});
  ASSERT_EQ(run(with_flag).code, 0);
  ASSERT_EQ(run(kappa_args(src, dir + "/header")).code, 0);
  EXPECT_EQ(read_json(dir + "/flag/result.json")["kappa"], read_json(dir + "/header/result.json")["kappa"]);
  auto conflict = kappa_args(src, dir + "/conflict");
  conflict.insert(conflict.end(), {"--angle", "90"});
  const auto r = run(conflict);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("kappa_skewed_45deg_synthetic.csv:2: angle = 45 (the file's header) conflicts with --angle 90"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/conflict"));
  const auto bad = write(dir, "bad_angle.csv", "# angle = wide\noverlap_m,force_N\n1e-4,1\n2e-4,3\n3e-4,5\n");
  const auto rb = run(kappa_args(bad, dir + "/bad"));
  EXPECT_EQ(rb.code, 2);
  EXPECT_NE(rb.err.find("bad_angle.csv:1: angle = wide: not a number"), std::string::npos) << rb.err;
}

TEST(CalibrateCli, ByteOrderMarkIsAcceptedAndFallingForceRefused) {
  const auto dir = test_dir();
  const std::string rows = "overlap_m,force_N\n1e-4,1\n2e-4,3\n3e-4,5\n4e-4,7.5\n";
  const auto bom = write(dir, "bom.csv", "\xEF\xBB\xBF" + rows);
  EXPECT_EQ(run(kappa_args(bom, dir + "/bom")).code, 0);
  const auto falling = write(dir, "falling.csv", "overlap_m,force_N\n1e-4,7.5\n2e-4,5\n3e-4,3\n4e-4,1\n");
  const auto r = run(kappa_args(falling, dir + "/falling"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("falling.csv:2-5: force_N falls with overlap_m"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/falling"));
}
