// Every problem/spec YAML: the same file through each schema's reader (experience spec,
// closed-loop problem, adjustment, patches, dataset, planner benchmark, lift batch, lift
// options). The seeds hold one file of each kind, so each reader gets inputs close to its own.
#include "fuzz_util.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/experiments/adjust.hpp"
#include "tactigrasp/experiments/closed_loop.hpp"
#include "tactigrasp/experiments/dataset.hpp"
#include "tactigrasp/experiments/lift_batch.hpp"
#include "tactigrasp/experiments/patches.hpp"
#include "tactigrasp/experiments/planner_benchmark.hpp"
#include "tactigrasp/physics/lift_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tg::fuzz::expect_ok_or_error;
  const std::string_view text = tg::fuzz::as_view(data, size);
  const std::string path = tg::fuzz::write_file("spec.yaml", text);
  expect_ok_or_error([&] { tg::experience::load_experience_spec(path); });
  expect_ok_or_error([&] { tg::experiments::load_closed_loop_spec(path); });
  expect_ok_or_error([&] { tg::experiments::load_adjust_experiment_spec(path); });
  expect_ok_or_error([&] { tg::experiments::load_patches_experiment_spec(path); });
  expect_ok_or_error([&] { tg::experiments::load_dataset_spec(path); });
  expect_ok_or_error([&] { tg::experiments::load_planner_benchmark_spec(path); });
  expect_ok_or_error([&] { tg::experiments::load_lift_batch_spec(path, "objects.yaml"); });
  expect_ok_or_error([&] {
    tg::physics::LiftOptions o;
    tg::physics::lift_options_schema().read(tg::load_yaml_string(std::string(text), "options.yaml"), o);
    o.validate();
  });
  return 0;
}
