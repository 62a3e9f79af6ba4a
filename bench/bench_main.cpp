// rockcreep benchmarks: named scenes, CSV on stdout (scene, repeats, metric,
// value, unit) plus the build configuration. Speed is measured here, never
// asserted by a test.
#include "bonds/bond_network.h"
#include "scenarios/crush.h"
#include "scenarios/crush_scenario.h"
#include "scenarios/oedometer_scenario.h"

#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <functional>
#include <numeric>
#include <string>

using namespace rc;
using Clock = std::chrono::steady_clock;

namespace {

double secondsOf(const std::function<void()> &work) {
  const auto start = Clock::now();
  work();
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void row(const char *scene, int repeats, const char *metric, double value, const char *unit) {
  fmt::print("{},{},{},{:.6g},{}\n", scene, repeats, metric, value, unit);
}

void benchBondNetwork() {
  for (const char *shape : {"d", "hex61"}) {
    const ClusterGeometry g = makeCluster(shape, 0.018);
    std::vector<int> cells(g.cellCount()), bonds(g.bonds.size());
    std::iota(cells.begin(), cells.end(), 0);
    std::iota(bonds.begin(), bonds.end(), 0);
    const int repeats = 200;
    std::unique_ptr<BondNetwork> network;
    const double factor_s = secondsOf([&] {
      for (int i = 0; i < repeats; ++i)
        network = std::make_unique<BondNetwork>(g, cells, bonds, BondStiffness{});
    });
    const std::vector<CellLoad> loads = {
        {0, Vec2(0, -1e5), g.cell_centres_m[0]},
        {g.cellCount() - 1, Vec2(0, 1e5), g.cell_centres_m.back()}};
    const double solve_s = secondsOf([&] {
      for (int i = 0; i < repeats * 10; ++i) network->solve(loads);
    });
    const std::string scene = fmt::format("bond_network_{}", shape);
    row(scene.c_str(), repeats, "factorize", 1e6 * factor_s / repeats, "us");
    row(scene.c_str(), repeats * 10, "solve", 1e6 * solve_s / (repeats * 10), "us");
  }
}

void benchCrushBatch(int particles) {
  CrushTestDef def;
  std::vector<CrushResult> results;
  const double wall_s = secondsOf([&] { results = runCrushBatch(def, 1, particles, 0, 1); });
  long steps = 0, failures = 0;
  for (const CrushResult &r : results) {
    steps += r.settle_steps;
    failures += long(r.failures.size());
  }
  row("crush_batch", particles, "wall_per_particle", 1e3 * wall_s / particles, "ms");
  row("crush_batch", particles, "settle_steps_per_particle", double(steps) / particles, "steps");
  row("crush_batch", particles, "failures_per_particle", double(failures) / particles, "cracks");
}

// Issue 3's side-by-side: one specimen at 1.14 MPa, every bond-load model.
void benchBondLoads(double side_m) {
  const std::string file = std::string(ROCKCREEP_SOURCE_DIR) + "/scenarios/oedometer_creep.toml";
  const RunContext context = resolveScenario(
      file, {fmt::format("sample.width_m={}", side_m), fmt::format("sample.height_m={}", side_m)},
      "");
  const OedometerDef def = oedometerDef(context.params, context.scenario_file);
  const auto probes = probeBondLoads(
      def, 1, {1.14e6},
      {BondLoadModel::box2d, BondLoadModel::pair_split, BondLoadModel::min_energy}, true);
  const std::vector<double> &reference = probes[2].equivalent_Pa_sqrt_m; // min_energy
  std::vector<std::size_t> top(reference.size());
  std::iota(top.begin(), top.end(), 0);
  std::sort(top.begin(), top.end(), [&](auto a, auto b) { return reference[a] > reference[b]; });
  top.resize(std::max<std::size_t>(1, top.size() / 100));
  for (const BondLoadProbe &p : probes) {
    const std::string scene = fmt::format("bond_loads_{}_clusters_{}", p.particles, p.model);
    double worst = 0.0; // top 1 % of min_energy's K_e: largest relative difference
    for (std::size_t i : top)
      worst = std::max(worst, std::abs(p.equivalent_Pa_sqrt_m[i] / reference[i] - 1.0));
    row(scene.c_str(), 1, "contacts", p.contacts, "points");
    row(scene.c_str(), 1, "max_bond_tension", p.max_tension_Pa / 1e6, "MPa");
    row(scene.c_str(), 1, "p99_bond_tension", p.p99_tension_Pa / 1e6, "MPa");
    row(scene.c_str(), 1, "self_equilibrated_share", p.self_equilibrated_share, "1");
    row(scene.c_str(), 1, "dormant", p.dormant, "1");
    row(scene.c_str(), 1, "subcritical", p.subcritical, "1");
    row(scene.c_str(), 1, "critical", p.critical, "1");
    row(scene.c_str(), 1, "top1pct_Ke_vs_min_energy", worst, "1");
    row(scene.c_str(), 1, "solve", p.solve_ms, "ms");
  }
}

} // namespace

int main(int argc, char **argv) {
  const char *only = argc > 1 ? argv[1] : "";
  fmt::print("# rockcreep {} bench, build {}, compiler {}\n", ROCKCREEP_VERSION,
#ifdef NDEBUG
             "optimized",
#else
             "debug",
#endif
             __VERSION__);
  fmt::print("scene,repeats,metric,value,unit\n");
  if (!*only || !std::strcmp(only, "bond_network")) benchBondNetwork();
  if (!*only || !std::strcmp(only, "crush_batch")) benchCrushBatch(30);
  if (!*only || !std::strcmp(only, "bond_loads")) {
    benchBondLoads(0.12);  // about 150 clusters
    benchBondLoads(0.225); // about 550 clusters
  }
  return 0;
}
