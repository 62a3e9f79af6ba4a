// `rockcreep compare` end to end: a tiny crushing batch against the paper and
// against a reference of strengths, and synthetic oedometer runs written here
// against a reference with known curves.
#include "analysis/weibull.h"

#include "cli_run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using rc::test::readJsonFile;
using rc::test::slurpFile;
using rc::test::writeTextFile;

namespace {

int runCli(const std::string &arguments) {
  const std::string command =
      std::string(ROCKCREEP_CLI) + " " + arguments + " >/dev/null 2>/dev/null";
  return WEXITSTATUS(std::system(command.c_str()));
}

std::string sourceFile(const std::string &name) {
  return std::string(ROCKCREEP_SOURCE_DIR) + "/" + name;
}

// Rows of comparison.json with the given quantity.
std::vector<nlohmann::json> rows(const nlohmann::json &comparison, const std::string &quantity) {
  std::vector<nlohmann::json> out;
  for (const nlohmann::json &row : comparison.at("rows"))
    if (row.at("quantity") == quantity) out.push_back(row);
  return out;
}

// An oedometer run directory with the files a run writes (but snapshots:
// output.tables = false), as the run reader checks them.
void writeOedometerRun(const fs::path &dir, double stress_Pa, double lambda_t,
                       const std::string &status = "complete") {
  writeTextFile(
      dir / "manifest.json",
      nlohmann::json{{"program", "rockcreep"},
                     {"kind", "oedometer_creep"},
                     {"status", status},
                     {"parameters", {{"test.stress_Pa", stress_Pa}, {"output.tables", false}}}}
          .dump());
  writeTextFile(dir / "summary.json", nlohmann::json{{"lambda_t", lambda_t},
                                                     {"grading_max_size_m", 0.04},
                                                     {"creep_rows", 6},
                                                     {"events_rows", 0}}
                                          .dump());
  // Two loading rows and a critical cascade at t = 0 (creep strain counts
  // from its 0.021), then the creep events; counters zero, every relaxation balanced.
  const std::string rest = ",0,0,0,0,0,0,0,0,0,balanced,0,0.5\n";
  writeTextFile(dir / "creep.csv",
                "time_s,steps,axial_strain,porosity,kind,bonds_broken,fragments,clusters_broken,"
                "subcritical_cracks,critical_cracks,platen_stress_Pa,max_overlap_m,rigid_strain,"
                "elastic_strain,relax_stop,relax_residual,relative_humidity\n"
                "0,10,0.01,0.3,loading" +
                    rest + "0,20,0.02,0.3,loading" + rest + "0,30,0.021,0.3,critical" + rest +
                    "10,40,0.022,0.3,subcritical" + rest + "1000,50,0.023,0.3,subcritical" + rest +
                    "10000,50,0.023,0.3,end" + rest);
  writeTextFile(dir / "events.csv",
                "time_s,particle,bond,bond_x_m,bond_y_m,K_I_Pa_sqrt_m,K_II_Pa_sqrt_m,theta0_deg,"
                "Ke_over_Kc,drawn_half_length_m,half_length_m,kind,pattern,pieces\n");
  writeTextFile(dir / "psd_initial.csv", "size_m,percent_passing\n0.005,0\n0.04,100\n");
  writeTextFile(dir / "psd_final.csv",
                "size_m,percent_passing\n0.005,0\n0.01,20\n0.02,55\n0.04,100\n");
  writeTextFile(dir / "psd_sieves.csv",
                "sieve_m,percent_passing_initial,percent_passing_final\n0.005,0,0\n0.04,100,100\n");
}

} // namespace

TEST(CompareCli, CrushingBatchAgainstThePaperAndAgainstStrengths) {
  const fs::path base = fs::temp_directory_path() / "rockcreep_compare_crush";
  fs::remove_all(base);
  const fs::path run = base / "crush";
  ASSERT_EQ(runCli("run " + sourceFile("scenarios/single_particle_crush.toml") + " --out " +
                   run.string() +
                   " --set test.particles=6 --set output.vtk=false --set output.curves=false "
                   "--quiet"),
            0);
  const double m = readJsonFile(run / "weibull.json").at("m").get<double>();

  // Against the paper: m = 5.7 for A = 0.5, s = 0.1 (the scenario's values).
  // The figure script runs too; whether it works does not matter here.
  ASSERT_EQ(runCli("compare " + run.string() + " " + sourceFile("data/paper_results.toml")), 0);
  EXPECT_TRUE(fs::exists(run / "comparison" / "paper_results" / "comparison.csv"));
  const nlohmann::json paper =
      readJsonFile(run / "comparison" / "paper_results" / "comparison.json");
  ASSERT_EQ(paper.at("runs").size(), 1u);
  const auto m_rows = rows(paper, "weibull_m");
  ASSERT_EQ(m_rows.size(), 1u); // the A = 0.1, s = 0.05 entry does not match
  EXPECT_EQ(m_rows[0].at("ours").get<double>(), m);
  EXPECT_EQ(m_rows[0].at("reference").get<double>(), 5.7);
  EXPECT_NEAR(m_rows[0].at("difference").get<double>(), m - 5.7, 1e-12);
  EXPECT_NEAR(m_rows[0].at("ratio").get<double>(), m / 5.7, 1e-12);
  const auto sigma_rows = rows(paper, "weibull_sigma0");
  ASSERT_EQ(sigma_rows.size(), 1u);
  EXPECT_TRUE(sigma_rows[0].at("reference").is_null()); // the paper prints none

  // Against strengths: the reference m is their Weibull fit.
  const std::vector<double> strengths = {2.1e7, 2.6e7, 2.9e7, 3.2e7, 3.4e7, 3.9e7};
  writeTextFile(base / "strengths.toml",
                "format = \"rockcreep-reference\"\nversion = 1\n"
                "source = \"test\"\n[[crushing]]\nlabel = \"mine\"\n"
                "diameter_m = 0.018\n"
                "strength_Pa = [2.1e7, 2.6e7, 2.9e7, 3.2e7, 3.4e7, 3.9e7]\n");
  ASSERT_EQ(runCli("compare " + run.string() + " " + (base / "strengths.toml").string() +
                   " --out " + (base / "mine").string() + " --no-figure"),
            0);
  EXPECT_TRUE(fs::exists(base / "mine" / "comparison.csv"));
  const nlohmann::json mine = readJsonFile(base / "mine" / "comparison.json");
  const rc::WeibullFit fit = rc::fitWeibull(strengths);
  const auto mine_m = rows(mine, "weibull_m");
  ASSERT_EQ(mine_m.size(), 1u);
  EXPECT_EQ(mine_m[0].at("ours").get<double>(), m);
  EXPECT_NEAR(mine_m[0].at("reference").get<double>(), fit.modulus_m, 1e-12);
  EXPECT_NEAR(rows(mine, "weibull_sigma0")[0].at("reference").get<double>(), fit.characteristic_Pa,
              1e-6);
  const std::string csv = slurpFile(base / "mine" / "comparison.csv");
  EXPECT_EQ(csv.rfind("quantity,run,ours,reference,difference,ratio,unit,note\n", 0), 0u);
}

TEST(CompareCli, SyntheticOedometerRunsAgainstKnownCurves) {
  const fs::path base = fs::temp_directory_path() / "rockcreep_compare_oedometer";
  fs::remove_all(base);
  // Ours at 10 mm passes 20 %, the reference 30 %; at 20 mm 55 % and 50 %:
  // KS = 0.10 at 10 mm. A second, initial psd with no stress is the only one.
  writeTextFile(base / "reference.toml",
                "format = \"rockcreep-reference\"\nversion = 1\nsource = \"test\"\n"
                "[[psd]]\nlabel = \"final\"\nstage = \"final\"\nstress_Pa = 1.14e6\n"
                "size_m = [0.005, 0.01, 0.02, 0.04]\npercent_passing = [0, 30, 50, 100]\n"
                "[[psd]]\nlabel = \"initial\"\nstage = \"initial\"\n"
                "size_m = [0.005, 0.04]\npercent_passing = [0, 100]\n"
                "[[creep_curve]]\nlabel = \"flat\"\nstress_Pa = 1.14e6\n"
                "time_s = [1, 1e6]\ncreep_strain = [0.001, 0.001]\n"
                "[[lambda_t]]\nlabel = \"points\"\nstress_Pa = [1.14e6]\nlambda_t = [2e-4]\n"
                "[[lambda_t_fit]]\nlabel = \"law\"\na = 3e-4\nb = 1.6\n");
  const fs::path run = base / "single";
  writeOedometerRun(run, 1.14e6, 3e-4);
  ASSERT_EQ(
      runCli("compare " + run.string() + " " + (base / "reference.toml").string() + " --no-figure"),
      0);
  const nlohmann::json c = readJsonFile(run / "comparison" / "reference" / "comparison.json");
  const auto ks = rows(c, "psd_final_ks");
  ASSERT_EQ(ks.size(), 1u);
  EXPECT_NEAR(ks[0].at("difference").get<double>(), 0.10, 1e-12);
  EXPECT_TRUE(ks[0].at("ours").is_null());
  // Area: three segments of log10(2) decades: 0 -> -10 %, -10 -> +5 % (crossing), +5 -> 0 %.
  const double w = std::log10(2.0);
  const double area = 0.5 * 0.1 * w + (0.1 * 0.1 + 0.05 * 0.05) / (2 * 0.15) * w + 0.5 * 0.05 * w;
  EXPECT_NEAR(rows(c, "psd_final_area_decades")[0].at("difference").get<double>(), area, 1e-12);
  const auto initial = rows(c, "psd_initial_ks");
  ASSERT_EQ(initial.size(), 1u);
  EXPECT_EQ(initial[0].at("difference").get<double>(), 0.0);
  EXPECT_NE(initial[0].at("note").get<std::string>().find("the only one"), std::string::npos);

  // Creep strain counts from the last row at t = 0 (0.021): ours 0 / 0.001 /
  // 0.002 on [1, 10) / [10, 1000) / [1000, 1e4] s against the reference's
  // 0.001 is off by 0.001 on half of the ln t range: RMS 0.001 / sqrt(2),
  // to the resolution of 200 points.
  const auto creep = rows(c, "creep_rms");
  ASSERT_EQ(creep.size(), 1u);
  EXPECT_NEAR(creep[0].at("difference").get<double>(), 0.001 / std::sqrt(2.0), 2e-5);
  EXPECT_NE(creep[0].at("note").get<std::string>().find("t = 1 to 1e+04 s"), std::string::npos);

  // lambda_t: the [[lambda_t]] point wins over the fit.
  const auto lambda = rows(c, "lambda_t_ratio");
  ASSERT_EQ(lambda.size(), 1u);
  EXPECT_NEAR(lambda[0].at("ratio").get<double>(), 1.5, 1e-12);
  EXPECT_TRUE(rows(c, "lambda_t_fit_a").empty()); // one stress: no fit

  // A set: two stresses on the reference law, one run still running: an
  // error, or with --allow-partial skipped.
  const fs::path set = base / "set";
  for (double stress : {0.54e6, 1.94e6})
    writeOedometerRun(set / ("s" + std::to_string(int(stress / 1e4))), stress,
                      3e-4 * std::pow(stress / 1e6, 1.6));
  writeOedometerRun(set / "unfinished", 1.14e6, 1.0, "running");
  EXPECT_EQ(
      runCli("compare " + set.string() + " " + (base / "reference.toml").string() + " --no-figure"),
      2);
  ASSERT_EQ(runCli("compare " + set.string() + " " + (base / "reference.toml").string() +
                   " --no-figure --allow-partial"),
            0);
  const nlohmann::json s = readJsonFile(set / "comparison" / "reference" / "comparison.json");
  EXPECT_EQ(s.at("runs").size(), 2u);
  const auto a = rows(s, "lambda_t_fit_a"), b = rows(s, "lambda_t_fit_b");
  ASSERT_EQ(a.size(), 1u); // the [[lambda_t]] table has one stress: no fit of it
  EXPECT_NEAR(a[0].at("ratio").get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(b[0].at("difference").get<double>(), 0.0, 1e-12);
  // No point at 0.54 or 1.94 MPa: lambda_t from the fit, ratio 1.
  for (const auto &row : rows(s, "lambda_t_ratio"))
    EXPECT_NEAR(row.at("ratio").get<double>(), 1.0, 1e-12);

  // Errors: exit status 2.
  EXPECT_EQ(
      runCli("compare " + (base / "missing").string() + " " + (base / "reference.toml").string()),
      2);
  fs::create_directories(base / "empty");
  EXPECT_EQ(
      runCli("compare " + (base / "empty").string() + " " + (base / "reference.toml").string()), 2);
  writeTextFile(base / "bad.toml", "format = \"rockcreep-reference\"\nversion = 1\n");
  EXPECT_EQ(runCli("compare " + run.string() + " " + (base / "bad.toml").string()), 2);
}

TEST(CompareCli, ReferenceGradingOutsideTheRunsIsRefused) {
  // The run's grading reaches 40 mm. A reference reaching 3 mm (a file in the
  // wrong unit, or of another specimen) is refused with its file, line and
  // key; one reaching 4 mm (10 times apart, the limit) is compared.
  const fs::path base = rc::test::freshTempDir("rockcreep_compare_psd_range");
  writeOedometerRun(base / "run", 1.14e6, 3e-4);
  auto reference = [&](const std::string &name, const std::string &sizes) {
    writeTextFile(base / name, "format = \"rockcreep-reference\"\nversion = 1\nsource = \"test\"\n"
                               "[[psd]]\nlabel = \"small\"\nstage = \"final\"\n"
                               "stress_Pa = 1.14e6\nsize_m = " +
                                   sizes + "\npercent_passing = [0, 100]\n");
    return (base / name).string();
  };
  const rc::test::CliOutcome far =
      rc::test::runCliCapture("compare " + (base / "run").string() + " " +
                              reference("far.toml", "[0.0002, 0.003]") + " --no-figure");
  EXPECT_EQ(far.status, 2) << far.stderr_text;
  EXPECT_NE(far.stderr_text.find("far.toml:4: key 'size_m'"), std::string::npos) << far.stderr_text;
  EXPECT_NE(far.stderr_text.find("0.04 m"), std::string::npos) << far.stderr_text;
  EXPECT_EQ(runCli("compare " + (base / "run").string() + " " +
                   reference("near.toml", "[0.0002, 0.004]") + " --no-figure"),
            0);
}

TEST(CompareCli, RunsAsTheReferenceAgreeWithThemselves) {
  // A set (or a run) can be the reference, e.g. the same specimen with disk
  // cells: compared with itself every distance is 0 and every ratio 1, and the
  // reference it was turned into is a valid reference file.
  const fs::path base = fs::temp_directory_path() / "rockcreep_compare_runs";
  fs::remove_all(base);
  for (double stress : {0.54e6, 1.14e6, 1.94e6})
    writeOedometerRun(base / "set" / ("s" + std::to_string(int(stress / 1e4))), stress,
                      2e-4 * std::pow(stress / 1e6, 1.3));
  ASSERT_EQ(runCli("compare " + (base / "set").string() + " " + (base / "set").string() +
                   " --out " + (base / "self").string() + " --no-figure"),
            0);
  const nlohmann::json c = readJsonFile(base / "self" / "comparison.json");
  for (const char *distance :
       {"psd_final_ks", "psd_final_area_decades", "psd_initial_ks", "creep_rms"}) {
    const auto found = rows(c, distance);
    ASSERT_FALSE(found.empty()) << distance;
    for (const auto &row : found) EXPECT_NEAR(row.at("difference").get<double>(), 0.0, 1e-15);
  }
  ASSERT_EQ(rows(c, "lambda_t_ratio").size(), 3u); // one [[lambda_t]] point per stress
  for (const auto &row : rows(c, "lambda_t_ratio")) EXPECT_EQ(row.at("ratio").get<double>(), 1.0);
  for (const auto &row : rows(c, "lambda_t_fit_b"))
    EXPECT_NEAR(row.at("difference").get<double>(), 0.0, 1e-12);
  // The written reference is read back by compare like any other file.
  ASSERT_TRUE(fs::exists(base / "self" / "reference.toml"));
  EXPECT_EQ(runCli("compare " + (base / "set").string() + " " +
                   (base / "self" / "reference.toml").string() + " --no-figure --out " +
                   (base / "again").string()),
            0);
  EXPECT_EQ(slurpFile(base / "again" / "comparison.csv").size() > 0, true);
}

TEST(CompareCli, PaperSizeLawAtTheRunsMaximumSize) {
  // Against the paper: lambda_t_ratio rows for the eight Table 2 fits and for
  // Eq. 16 evaluated at the run's d_max (40 mm here).
  const fs::path base = fs::temp_directory_path() / "rockcreep_compare_eq16";
  fs::remove_all(base);
  writeOedometerRun(base / "run", 1.14e6, 3e-4);
  ASSERT_EQ(runCli("compare " + (base / "run").string() + " " +
                   sourceFile("data/paper_results.toml") + " --no-figure"),
            0);
  const nlohmann::json c =
      readJsonFile(base / "run" / "comparison" / "paper_results" / "comparison.json");
  const auto ratios = rows(c, "lambda_t_ratio");
  ASSERT_EQ(ratios.size(), 9u);
  const double a = 8.192e-7 * std::pow(40.0, 1.1794), b = -0.875 * std::log(40.0) + 5.56;
  const nlohmann::json &eq16 = ratios.back();
  EXPECT_NE(eq16.at("note").get<std::string>().find("eq16 at d_max = 40 mm"), std::string::npos);
  EXPECT_NEAR(eq16.at("reference").get<double>(), a * std::pow(1.14, b), 1e-15);
  EXPECT_NEAR(eq16.at("ratio").get<double>(), 3e-4 / (a * std::pow(1.14, b)), 1e-9);
}
