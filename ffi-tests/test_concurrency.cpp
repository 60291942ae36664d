// Concurrency through the C++ API: learners on several threads sharing ONE gripper, ONE object
// and ONE built-in evaluator give bit for bit the chains and grasps of sequential runs with the
// same seeds (evaluations on the shared evaluator too); then a bounded stress test creates, runs
// and frees handles of every kind on all cores, sharing some of them across threads and freeing
// them in varying orders. Under valgrind (GMC_TEST_UNDER_VALGRIND,
// set by the CMake) the sizes shrink so the test stays under a minute there.
#include "graspmc.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "gmc_check.h"

#ifndef GMC_TEST_DATA
#error "GMC_TEST_DATA must name the ffi-tests/data folder"
#endif

namespace {

const bool under_valgrind = std::getenv("GMC_TEST_UNDER_VALGRIND") != nullptr;

// What one learner found: its post-burn-in chain and learned grasps.
struct Outcome {
  std::vector<graspmc::ChainSample> chain;
  std::vector<graspmc::LearnedGrasp> grasps;
};

// Bit for bit (NaN, -0.0 and all): these C structs have no padding.
template <typename T>
bool same_bits(const std::vector<T> &a, const std::vector<T> &b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// gmc_grasp_result has padding after `status`: compared field by field, ε bit for bit.
bool same_bits(const std::vector<graspmc::GraspResult> &a, const std::vector<graspmc::GraspResult> &b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const auto &x, const auto &y) {
           return x.status == y.status && std::memcmp(&x.quality, &y.quality, sizeof x.quality) == 0 &&
                  x.contact_count == y.contact_count && x.joint_count == y.joint_count;
         });
}

// A small Kameleon learner with darting (the paths with the most state) for job `job`.
graspmc::LearnerOptions job_options(unsigned job) {
  graspmc::LearnerOptions options = graspmc::learner_options_default();
  options.seed = 1000 + job;
  options.sketch_seed = 2000 + job;
  options.bias = job % 2 == 0 ? GMC_BIAS_WEAK : GMC_BIAS_IMPARTIAL;
  options.translation_weight = 0.02 + 0.01 * job;
  options.sketch_size = under_valgrind ? 30 : 200;
  options.subsample = under_valgrind ? 20 : 50;
  options.burn_in = under_valgrind ? 5 : 20;
  options.dart_radius = 2.5;
  return options;
}

Outcome learn(const graspmc::Evaluator &evaluator, const std::vector<graspmc::Pose> &demos, unsigned job) {
  graspmc::Learner learner = graspmc::Learner::create(evaluator, demos, job_options(job));
  learner.run(under_valgrind ? 10 : 200);
  return Outcome{learner.chain(), learner.grasps()};
}

// Runs `body(i)` for i in [0, count) on `count` threads, all released at once; an exception on a
// thread is a failed check (it must not escape the thread).
template <typename Body>
void on_threads(unsigned count, Body body) {
  std::atomic<bool> go{false};
  std::atomic<unsigned> failures{0};
  std::vector<std::thread> threads;
  for (unsigned i = 0; i < count; i++) {
    threads.emplace_back([&, i] {
      while (!go.load()) std::this_thread::yield();
      try {
        body(i);
      } catch (const std::exception &error) {
        std::fprintf(stderr, "thread %u: %s\n", i, error.what());
        failures++;
      }
    });
  }
  go = true;
  for (std::thread &thread : threads) thread.join();
  gmc_check_failures += static_cast<int>(failures.load());
}

// Valid grasps of the bundled gripper on the plate's rim (made by the search of `graspmc
// demos --object plate --count 3`, which takes seconds, too long for valgrind).
std::vector<graspmc::Pose> plate_rim_demonstrations() {
  return {{{-0.13349979260472392, 0.054976137742762624, 0.01880034636556274},
           {0.474400159432653, -0.6015816501235927, 0.43357640122027175, -0.47440015943265323}},
          {{0.11995803537569841, -0.07915985539878864, 0.016255595599533712},
           {0.4984117756671815, -0.4944516031696612, -0.5086148010779143, 0.4984117756671815}},
          {{-0.11322698412962848, -0.08864447123651377, 0.015952865744256604},
           {0.5068828380320585, 0.45751804974566507, 0.5261338338997551, 0.5068828380320584}}};
}

void shared_handles_give_the_sequential_results() {
  const graspmc::Gripper gripper = graspmc::Gripper::bundled();
  const graspmc::Object object = graspmc::Object::bundled("plate");
  const graspmc::Evaluator evaluator = graspmc::Evaluator::builtin(gripper, object);
  const unsigned jobs = 4;

  // The rim demonstrations, and poses to evaluate: those, one above the centre, one far away,
  // one inside the plate.
  const std::vector<graspmc::Pose> demos = plate_rim_demonstrations();
  std::vector<graspmc::Pose> poses = demos;
  poses.push_back({{0.0, 0.0, 0.1}, {0.0, 1.0, 0.0, 0.0}});
  poses.push_back({{1.0, 1.0, 1.0}, {1.0, 0.0, 0.0, 0.0}});
  poses.push_back({{0.0, 0.0, 0.002}, {1.0, 0.0, 0.0, 0.0}});
  const auto evaluate_all = [&] {
    std::vector<graspmc::GraspResult> results;
    for (const graspmc::Pose &pose : poses) results.push_back(evaluator.evaluate_result(pose));
    return results;
  };
  const std::vector<graspmc::GraspResult> evaluated = evaluate_all();
  for (std::size_t i = 0; i < demos.size(); i++) CHECK(evaluated[i].status == GMC_GRASP_VALID);

  std::vector<Outcome> sequential;
  for (unsigned job = 0; job < jobs; job++) sequential.push_back(learn(evaluator, demos, job));
  std::vector<Outcome> concurrent(jobs);
  std::vector<std::vector<graspmc::GraspResult>> results(jobs);
  on_threads(jobs, [&](unsigned job) {
    results[job] = evaluate_all();
    concurrent[job] = learn(evaluator, demos, job);
  });
  for (unsigned job = 0; job < jobs; job++) {
    CHECK(!sequential[job].chain.empty());
    CHECK(!sequential[job].grasps.empty());
    if (!same_bits(sequential[job].chain, concurrent[job].chain)) {
      std::fprintf(stderr, "job %u: the chain on a thread differs from the sequential one\n", job);
      gmc_check_failures++;
    }
    if (!same_bits(sequential[job].grasps, concurrent[job].grasps)) {
      std::fprintf(stderr, "job %u: the grasps on a thread differ from the sequential ones\n", job);
      gmc_check_failures++;
    }
    if (!same_bits(evaluated, results[job])) {
      std::fprintf(stderr, "job %u: evaluations on a thread differ from the sequential ones\n", job);
      gmc_check_failures++;
    }
  }
  // Different seeds gave different chains: the comparison above is not between constants.
  CHECK(!same_bits(sequential[0].chain, sequential[1].chain));
}

// A quality of its own for the callback evaluators: a bump around one grasp.
double bump(const graspmc::Pose &grasp) {
  const double dx = grasp.position[0] - 0.05, dz = grasp.position[2] - 0.1;
  return std::max(0.0, 1.0 - (dx * dx + dz * dz) / 4e-4);
}

// One round of the stress test on one thread: every handle type made, used briefly and freed,
// some from the shared handles, freed in an order that depends on the round.
void stress_round(unsigned thread, unsigned round, const graspmc::Gripper &shared_gripper,
                  const graspmc::Object &shared_object, const graspmc::Evaluator &shared_evaluator) {
  const std::vector<graspmc::Pose> demos = {{{0.05, 0.0, 0.1}, {1.0, 0.0, 0.0, 0.0}}};
  graspmc::Gripper gripper = round % 2 == 0 ? graspmc::Gripper::bundled()
                                            : graspmc::Gripper::load_urdf(std::string(GMC_TEST_DATA) + "/box_gripper.urdf");
  graspmc::Object object = graspmc::Object::bundled(round % 3 == 0 ? "pitcher" : round % 3 == 1 ? "pan" : "plate");
  graspmc::Evaluator own = graspmc::Evaluator::builtin(round % 2 == 0 ? gripper : shared_gripper,
                                                       thread % 2 == 0 ? object : shared_object);
  graspmc::Evaluator quality = graspmc::Evaluator::from_quality([](const graspmc::Pose &grasp) { return bump(grasp); });
  // The evaluator keeps its own references: the gripper and object may go first.
  if (round % 2 == 1) {
    gripper = graspmc::Gripper(nullptr);
    object = graspmc::Object(nullptr);
  }
  (void)own.evaluate(demos[0]);
  (void)shared_evaluator.evaluate(demos[0]);

  graspmc::LearnerOptions options = graspmc::learner_options_default();
  options.seed = thread * 100 + round;
  options.algorithm = GMC_ALGORITHM_RANDOM_WALK;
  options.burn_in = 2;
  // A learner needs a valid demonstration: the rim grasps for the shared evaluator (the bundled
  // gripper on the plate), the bump's centre for the quality callback.
  graspmc::Learner walk = round % 2 == 0 ? graspmc::Learner::create(shared_evaluator, plate_rim_demonstrations(), options)
                                         : graspmc::Learner::create(quality, demos, options);
  options.algorithm = GMC_ALGORITHM_KAMELEON;
  options.sketch_size = 20;
  options.subsample = 10;
  graspmc::Learner kameleon = graspmc::Learner::create(quality, demos, options);
  quality = graspmc::Evaluator(nullptr);  // the learner keeps it
  walk.run(3);
  kameleon.run(5);
  CHECK(kameleon.chain().size() == 5);

  graspmc::SamplerOptions sampler_options = graspmc::sampler_options_default();
  sampler_options.seed = round;
  sampler_options.burn_in = 5;
  graspmc::Sampler sampler = graspmc::Sampler::euclidean(
      {0.0, 0.0}, [](const double *x, std::size_t) { return -0.5 * (x[0] * x[0] + x[1] * x[1]); }, sampler_options);
  CHECK(sampler.run(10).size() == 20);
}

void stress_on_all_cores() {
  const graspmc::Gripper gripper = graspmc::Gripper::bundled();
  const graspmc::Object object = graspmc::Object::bundled("plate");
  const graspmc::Evaluator evaluator = graspmc::Evaluator::builtin(gripper, object);
  const unsigned threads = std::max(2u, std::thread::hardware_concurrency());
  const unsigned rounds = under_valgrind ? 2 : 12;
  on_threads(threads, [&](unsigned thread) {
    for (unsigned round = 0; round < rounds; round++) stress_round(thread, round, gripper, object, evaluator);
  });
  std::printf("stress: %u threads x %u rounds\n", threads, rounds);
}

// Runs `part` and prints how long it took.
template <typename Part>
void timed(const char *name, Part part) {
  const auto started = std::chrono::steady_clock::now();
  part();
  const std::chrono::duration<double> seconds = std::chrono::steady_clock::now() - started;
  std::printf("%s: %.2f s\n", name, seconds.count());
}

}  // namespace

int main() {
  timed("shared handles, sequential and concurrent", shared_handles_give_the_sequential_results);
  timed("stress on all cores", stress_on_all_cores);
  return gmc_check_finish("test_concurrency");
}
