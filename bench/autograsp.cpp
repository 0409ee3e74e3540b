// Autograsp time with the Barrett BH8-280 on the paper's five objects (the catalog), on a
// ~10k-triangle and a ~50k-triangle real mesh from Debian's libcgal-demo data (homer.off,
// armadillo.off, scaled to 12 cm), with FCL query counts.
//
// Each benchmark cycles through 12 palm poses (6 directions x 2 rolls, as `grasp
// --approach-dir`) and reports, besides Google Benchmark's mean time, the median and 90th
// percentile of the thread CPU time per grasp (median_ms, p90_ms) and the mean FCL queries per grasp. Modes:
//   close: from the pose the approach reached (the "open to contact" figure)
//   full:  guarded approach from outside the object, then close
// same_as_1mm: fraction of close-mode grasps whose final DOFs are within 5e-3 rad (a
// 0.1 mm gap at a 20 mm lever) of closing with 1 mm steps; max_dev_rad: the largest
// difference (the tunnelling / step-size check).
// Arguments after the benchmark flags: none. Set TG_CGAL_DATA to the folder holding
// data/meshes/ to skip extracting /usr/share/doc/libcgal-dev/data.tar.gz.
#include <benchmark/benchmark.h>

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

// Thread CPU time: the machine is shared, so wall time per grasp includes preemption.
double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

const hand::HandModel& barrett() {
  static const hand::HandModel h = hand::HandModel::load(TG_SOURCE_DIR "/models/hands/barrett_bh8_280");
  return h;
}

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

void BM_Autograsp(benchmark::State& state, const std::string& name, bool full, double max_sweep) {
  const auto& h = barrett();
  const Case& c = get_case(name);
  collision::World w(h, c.object.mesh);
  const auto open = h.state_from_dofs(h.default_dofs());
  sim::AutograspOptions opt;
  opt.approach = full;
  opt.max_sweep = max_sweep;
  const auto& poses = full ? c.start_poses : c.contact_poses;
  std::vector<double> ms;
  collision::QueryCounts q;
  double contacts = 0, ok = 0, contact_ms = 0, agree = 0, worst = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % poses.size();
    const double t0 = cpu_ms();
    const auto r = sim::autograsp(h, w, poses[k], open, opt);
    ms.push_back(cpu_ms() - t0);
    benchmark::DoNotOptimize(r.joints.data());
    q.collide += r.queries.collide;
    q.contacts += r.queries.contacts;
    contacts += static_cast<double>(r.contacts.size());
    contact_ms += 1e3 * r.contact_seconds;
    ok += r.status == sim::AutograspStatus::ok ? 1 : 0;
    if (!full) {
      const double dev = (r.state.dofs - c.reference[k]).cwiseAbs().maxCoeff();
      agree += dev < 5e-3 ? 1 : 0;
      worst = std::max(worst, dev);
    }
  }
  std::sort(ms.begin(), ms.end());
  const double n = static_cast<double>(ms.size());
  state.counters["triangles"] = static_cast<double>(c.object.mesh.num_faces());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p90_ms"] = ms[std::min(ms.size() - 1, static_cast<std::size_t>(0.9 * n))];
  state.counters["collide/grasp"] = static_cast<double>(q.collide) / n;
  state.counters["contacts_q/grasp"] = static_cast<double>(q.contacts) / n;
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
