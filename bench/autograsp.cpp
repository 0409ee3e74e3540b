// Autograsp time with the Barrett BH8-280 on the paper's five objects (the catalog), on a
// ~10k-triangle and a ~50k-triangle real mesh from Debian's libcgal-demo data (homer.off,
// armadillo.off, scaled to 12 cm), with FCL query counts.
//
// Each benchmark cycles through 12 palm poses (6 directions x 2 rolls, as `grasp
// --approach-dir`) and reports, besides Google Benchmark's mean time, the median and 90th
// percentile of the thread CPU time per grasp (median_ms, p90_ms) and the mean FCL queries per grasp
// (fcl/grasp; certified/grasp: queries answered by clearance bounds instead, bounds/grasp:
// bounds searched). Every grasp is repeated, interleaved and outside Google Benchmark's
// time, in a World with WorldOptions::certify = false (every query to FCL, the reference):
// ref_median_ms, ref_fcl/grasp, speedup = ref_median_ms / median_ms in the same run, and
// identical = fraction of grasps whose outcome (status, DOFs, joints, palm, contacts) is
// bit for bit the reference's. Modes:
//   close: from the pose the approach reached (the "open to contact" figure)
//   full:  guarded approach from outside the object, then close
// same_as_1mm: fraction of close-mode grasps whose final DOFs are within 5e-3 rad (a
// 0.1 mm gap at a 20 mm lever) of closing with 1 mm steps; max_dev_rad: the largest
// difference (the tunnelling / step-size check).
// Arguments after the benchmark flags: none. Set TG_CGAL_DATA to the folder holding
// data/meshes/ to skip extracting /usr/share/doc/libcgal-dev/data.tar.gz.
#include <benchmark/benchmark.h>

#include "bench_util.hpp"

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"

using namespace tg;

namespace {

using bench::barrett;
using bench::cpu_ms;

// The libcgal-demo meshes, extracted once next to the binary.
std::string cgal_mesh(const std::string& name) {
  if (const char* dir = std::getenv("TG_CGAL_DATA")) return std::string(dir) + "/data/meshes/" + name;
  const std::string out = "cgal-data";
  const std::string path = out + "/data/meshes/" + name;
  if (!std::filesystem::exists(path)) {
    std::filesystem::create_directories(out);
    const std::string cmd = "tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C " + out + " data/meshes/" + name;
    if (std::system(cmd.c_str()) != 0) return "";
  }
  return path;
}

struct Case {
  geometry::ResolvedObject object;
  std::vector<Pose> start_poses;     // outside the object
  std::vector<Pose> contact_poses;   // where the approach stopped
  std::vector<Eigen::VectorXd> reference;  // final DOFs closing with 1 mm steps
};

const Case& get_case(const std::string& name) {
  static std::map<std::string, Case> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Case c;
  geometry::ResolveOptions ro;
  ro.catalog_path = TG_SOURCE_DIR "/models/objects/objects.yaml";
  if (name == "homer_10k" || name == "armadillo_52k") {
    ro.scale_to = 0.12;
    ro.recentre = true;
    const std::string file = cgal_mesh(name == "homer_10k" ? "homer.off" : "armadillo.off");
    if (file.empty()) throw std::runtime_error("cannot extract the libcgal-demo meshes");
    c.object = geometry::resolve_object(file, ro);
  } else {
    c.object = geometry::resolve_object(name, ro);
  }
  const auto& h = barrett();
  const auto open = h.state_from_dofs(h.default_dofs());
  const std::vector<Vec3> dirs = {Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitX(),
                                  -Vec3::UnitY(), Vec3(1, 1, 0), Vec3(1, 0, 1)};
  collision::World w(h, c.object.mesh);
  for (const Vec3& d : dirs)
    for (double roll : {0.0, 0.7}) {
      const Pose T = sim::palm_pose_from_direction(h, open, c.object.mesh, c.object.mass.center_of_mass, d, roll);
      const auto r = sim::autograsp(h, w, T, open);
      c.start_poses.push_back(T);
      c.contact_poses.push_back(r.T_world_palm);
      sim::AutograspOptions fine;
      fine.approach = false;
      fine.max_sweep = 0.001;
      c.reference.push_back(sim::autograsp(h, w, r.T_world_palm, open, fine).state.dofs);
    }
  return cache.emplace(name, std::move(c)).first->second;
}

// Same outcome, field by field (the bounded queries must not change a single bit).
bool same_outcome(const sim::AutograspResult& a, const sim::AutograspResult& b) {
  if (a.status != b.status || a.state.dofs != b.state.dofs || a.joints != b.joints ||
      !a.T_world_palm.isApprox(b.T_world_palm, 0.0) || a.contacts.size() != b.contacts.size())
    return false;
  for (std::size_t i = 0; i < a.contacts.size(); ++i)
    if (a.contacts[i].point != b.contacts[i].point || a.contacts[i].link != b.contacts[i].link ||
        a.contacts[i].gap != b.contacts[i].gap)
      return false;
  return true;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void BM_Autograsp(benchmark::State& state, const std::string& name, bool full, double max_sweep) {
  const auto& h = barrett();
  const Case& c = get_case(name);
  collision::World w(h, c.object.mesh);
  collision::WorldOptions plain;
  plain.certify = false;
  collision::World reference(h, c.object.mesh, plain);
  const auto open = h.state_from_dofs(h.default_dofs());
  sim::AutograspOptions opt;
  opt.approach = full;
  opt.max_sweep = max_sweep;
  const auto& poses = full ? c.start_poses : c.contact_poses;
  std::vector<double> ms, ref_ms;
  collision::QueryCounts q, ref_q;
  double contacts = 0, ok = 0, contact_ms = 0, agree = 0, worst = 0, identical = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % poses.size();
    const double t0 = cpu_ms();
    const auto r = sim::autograsp(h, w, poses[k], open, opt);
    ms.push_back(cpu_ms() - t0);
    benchmark::DoNotOptimize(r.joints.data());
    // The reference (every query to FCL) on the same pose, interleaved so that both see
    // the same machine load; excluded from Google Benchmark's time.
    state.PauseTiming();
    const double t1 = cpu_ms();
    const auto ref = sim::autograsp(h, reference, poses[k], open, opt);
    ref_ms.push_back(cpu_ms() - t1);
    identical += same_outcome(r, ref) ? 1 : 0;
    ref_q.collide += ref.queries.collide;
    ref_q.contacts += ref.queries.contacts;
    state.ResumeTiming();
    q.collide += r.queries.collide;
    q.contacts += r.queries.contacts;
    q.certified += r.queries.certified;
    q.bounds += r.queries.bounds;
    contacts += static_cast<double>(r.contacts.size());
    contact_ms += 1e3 * r.contact_seconds;
    ok += r.status == sim::AutograspStatus::ok ? 1 : 0;
    if (!full) {
      const double dev = (r.state.dofs - c.reference[k]).cwiseAbs().maxCoeff();
      agree += dev < 5e-3 ? 1 : 0;
      worst = std::max(worst, dev);
    }
  }
  const double n = static_cast<double>(ms.size());
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  state.counters["triangles"] = static_cast<double>(c.object.mesh.num_faces());
  state.counters["median_ms"] = median(ms);
  state.counters["p90_ms"] = sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(0.9 * n))];
  state.counters["ref_median_ms"] = median(ref_ms);
  state.counters["speedup"] = median(ref_ms) / median(ms);  // reference / bounded, same run
  state.counters["identical"] = identical / n;             // fraction with the reference's outcome
  state.counters["fcl/grasp"] = static_cast<double>(q.total()) / n;
  state.counters["ref_fcl/grasp"] = static_cast<double>(ref_q.total()) / n;
  state.counters["collide/grasp"] = static_cast<double>(q.collide) / n;
  state.counters["contacts_q/grasp"] = static_cast<double>(q.contacts) / n;
  state.counters["certified/grasp"] = static_cast<double>(q.certified) / n;
  state.counters["bounds/grasp"] = static_cast<double>(q.bounds) / n;
  state.counters["contacts/grasp"] = contacts / n;
  state.counters["ok_frac"] = ok / n;
  state.counters["contact_ms"] = contact_ms / n;  // wall time, mean
  if (!full) {
    state.counters["same_as_1mm"] = agree / n;  // final DOFs within 5e-3 rad of 1 mm steps
    state.counters["max_dev_rad"] = worst;
  }
}

const bool registered = [] {
  for (const std::string name :
       {"snapple_bottle", "box", "detergent_bottle", "cup", "rock", "homer_10k", "armadillo_52k"})
    for (bool full : {false, true})
      benchmark::RegisterBenchmark(("autograsp/" + name + (full ? "/full" : "/close")).c_str(),
                                   [name, full](benchmark::State& s) { BM_Autograsp(s, name, full, 0.0); })
          ->Unit(benchmark::kMillisecond)
          ->Iterations(120);
  // The step bound: the default (half the thinnest link, 10.25 mm for the Barrett) vs others.
  for (const std::string name : {"homer_10k", "armadillo_52k"})
    for (double sweep : {0.0025, 0.005, 0.02})
      benchmark::RegisterBenchmark(("sweep/" + name + "/close/" + std::to_string(int(sweep * 1e4)) + "e-4m").c_str(),
                                   [name, sweep](benchmark::State& s) { BM_Autograsp(s, name, false, sweep); })
          ->Unit(benchmark::kMillisecond)
          ->Iterations(60);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
