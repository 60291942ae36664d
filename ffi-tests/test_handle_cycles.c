/* Create/use/free cycles of every handle type with flat memory: grippers (URDF and bundled, and
 * a failing load), objects (mesh file, bundled, triangles), evaluators (built-in, contact
 * callback, quality callback, and a refused registration), samplers, learners (random walk with
 * 0 and 3 iterations, Kameleon with a small sketch); 10,000 cycles of each but the two slow
 * bundled kinds (see CYCLE_KINDS). For each kind the test runs 1,000 cycles to warm up, reads
 * the resident set (/proc/self/statm) and glibc's heap in use (mallinfo2), runs the cycles,
 * and fails if either grew by more than its bound.
 *
 * RSS_BOUND, 256 KiB, is 26 bytes a cycle over 10,000 cycles, below the smallest heap block
 * glibc hands out (32 bytes with its header): leaking anything at all per cycle fails, while the
 * page-granular resident set moves by 0 to 90 KiB after the warm-up (the heap settling).
 * HEAP_BOUND, 64 KiB, counts bytes exactly: caches filling during the first few thousand cycles
 * (measured: up to 61 KB over 1,000 gripper cycles after a warm-up of 100, 20 KB over 10,000
 * after 1,000, flat after 2,000 in all) stay under it; a leak of 7 bytes a cycle over 10,000
 * cycles does not. ASan's quarantine and valgrind inflate the resident set by design, so under
 * either (ASan seen at compile time, GMC_TEST_UNDER_VALGRIND set by the CMake) the test runs a
 * few cycles of each kind for their leak checkers and skips the bounds; the CMake registers an
 * uninstrumented run, test_handle_cycles_rss, for them. */
#include <malloc.h>
#include <stdint.h>
#include <time.h>
#include <unistd.h>

#include "gmc_check.h"
#include "gmc_fixtures.h"

#ifndef GMC_TEST_DATA
#error "GMC_TEST_DATA must name the ffi-tests/data folder"
#endif

#if defined(__SANITIZE_ADDRESS__)
#define GMC_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GMC_UNDER_ASAN 1
#endif
#endif
#ifndef GMC_UNDER_ASAN
#define GMC_UNDER_ASAN 0
#endif

#define INSTRUMENTED_CYCLES 3
#define RSS_BOUND (256L * 1024L)
#define HEAP_BOUND (64L * 1024L)

static const gmc_pose above = {{0.0, 0.0, 0.1}, {0.0, 1.0, 0.0, 0.0}};

/* Wall-clock seconds. */
static double now(void) {
  struct timespec t;
  timespec_get(&t, TIME_UTC);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The resident set of this process in bytes. */
static long resident_bytes(void) {
  long size = 0, resident = 0;
  FILE *statm = fopen("/proc/self/statm", "r");
  if (statm == NULL || fscanf(statm, "%ld %ld", &size, &resident) != 2) {
    fprintf(stderr, "cannot read /proc/self/statm\n");
    exit(EXIT_FAILURE);
  }
  fclose(statm);
  return resident * sysconf(_SC_PAGESIZE);
}

/* Bytes of heap in use (glibc's count of allocated blocks): exact where the resident set moves in
 * pages. */
static long heap_in_use(void) { return (long)mallinfo2().uordblks; }

static double bump(const gmc_pose *grasp) {
  double dx = grasp->position[0], dz = grasp->position[2] - 0.1;
  return fmax(0.0, 1.0 - (dx * dx + dz * dz) / 4e-4);
}

static int32_t quality_of(void *user_data, const gmc_pose *grasp, double *quality) {
  (void)user_data;
  *quality = bump(grasp);
  return 0;
}

/* Two opposite contacts on the x axis, whatever the grasp. */
static int32_t contacts_of(void *user_data, const gmc_contact_query *query, gmc_contact_result *out) {
  (void)user_data;
  (void)query;
  memset(out->contacts, 0, 2 * sizeof out->contacts[0]);
  out->contacts[0].point[0] = 0.02;
  out->contacts[0].normal[0] = -1.0;
  out->contacts[1].point[0] = -0.02;
  out->contacts[1].normal[0] = 1.0;
  out->count = 2;
  return 0;
}

static int32_t log_density(void *user_data, const double *x, size_t dim, double *out) {
  (void)user_data;
  (void)dim;
  *out = -0.5 * (x[0] * x[0] + x[1] * x[1]);
  return 0;
}

/* Counts destroy calls: each registration that succeeds must end in exactly one. */
static long destroyed = 0;
static void count_destroy(void *user_data) {
  (void)user_data;
  destroyed++;
}

static const gmc_evaluator *quality_evaluator(void) {
  return gmc_fixture_quality_evaluator(quality_of, NULL, count_destroy);
}

/* The handles the cycles share (made once): an evaluator for the learners, the box gripper
 * and the cube for the built-in evaluators. */
static const gmc_evaluator *shared_quality;
static const gmc_gripper *shared_gripper;
static const gmc_object *shared_cube;

static void gripper_urdf(void) { gmc_gripper_free(gmc_fixture_box_gripper()); }

static void gripper_bundled(void) {
  const gmc_gripper *gripper = NULL;
  CHECK_OK(gmc_gripper_new_bundled(&gripper));
  gmc_gripper_free(gripper);
}

static void gripper_broken_urdf(void) {
  const gmc_gripper *gripper = NULL;
  CHECK_STATUS(gmc_gripper_load_urdf(GMC_TEST_DATA "/broken.urdf", NULL, &gripper), GMC_STATUS_PARSE_ERROR,
               "broken.urdf");
}

static void object_mesh(void) {
  const gmc_object *object = NULL;
  CHECK_OK(gmc_object_load_mesh(GMC_TEST_DATA "/tetrahedron.obj", NULL, &object));
  gmc_object_free(object);
}

static void object_bundled(void) {
  const gmc_object *object = NULL;
  CHECK_OK(gmc_object_new_bundled("plate", NULL, &object));
  gmc_object_free(object);
}

static void object_triangles(void) { gmc_object_free(gmc_fixture_cube()); }

/* A built-in evaluator that outlives the object it was made from, and evaluates. */
static void evaluator_builtin(void) {
  const gmc_object *object = gmc_fixture_cube();
  const gmc_evaluator *evaluator = NULL;
  gmc_grasp_result result;
  gmc_contact contacts[8];
  CHECK_OK(gmc_evaluator_new_builtin(shared_gripper, object, NULL, &evaluator));
  gmc_object_free(object);
  CHECK_OK(gmc_evaluator_evaluate(evaluator, &above, &result, contacts, 8, NULL, 0));
  gmc_evaluator_free(evaluator);
}

static void evaluator_builtin_shared(void) {
  const gmc_evaluator *evaluator = NULL;
  CHECK_OK(gmc_evaluator_new_builtin(shared_gripper, shared_cube, NULL, &evaluator));
  gmc_evaluator_free(evaluator);
}

static void evaluator_contact_callback(void) {
  gmc_contact_callback callback = {sizeof(gmc_contact_callback), NULL, contacts_of, count_destroy};
  const gmc_evaluator *evaluator = NULL;
  gmc_grasp_result result;
  CHECK_OK(gmc_evaluator_new_contact_callback(&callback, NULL, &evaluator));
  CHECK_OK(gmc_evaluator_evaluate(evaluator, &above, &result, NULL, 0, NULL, 0));
  gmc_evaluator_free(evaluator);
}

static void evaluator_quality_callback(void) {
  const gmc_evaluator *evaluator = quality_evaluator();
  gmc_grasp_result result;
  CHECK_OK(gmc_evaluator_evaluate(evaluator, &above, &result, NULL, 0, NULL, 0));
  gmc_evaluator_free(evaluator);
}

/* A registration refused for its parameters: nothing to free, destroy not called. */
static void evaluator_refused(void) {
  gmc_contact_callback callback = {sizeof(gmc_contact_callback), NULL, contacts_of, count_destroy};
  gmc_gws_params params;
  const gmc_evaluator *evaluator = NULL;
  CHECK_OK(gmc_gws_params_default(&params));
  params.friction = -1.0;
  CHECK_STATUS(gmc_evaluator_new_contact_callback(&callback, &params, &evaluator), GMC_STATUS_INVALID_ARGUMENT,
               "friction");
  destroyed++; /* the count the cycle expects */
}

static void sampler(void) {
  gmc_log_density target = {sizeof(gmc_log_density), NULL, log_density, count_destroy};
  gmc_sampler_options options;
  gmc_sampler *s = NULL;
  const double start[2] = {0.0, 0.0};
  double samples[2 * 5];
  CHECK_OK(gmc_sampler_options_default(&options));
  options.burn_in = 2;
  CHECK_OK(gmc_sampler_new_euclidean(2, start, &target, &options, &s));
  CHECK_OK(gmc_sampler_run(s, 5, samples, NULL));
  gmc_sampler_free(s);
}

static void learner_with(uint32_t algorithm, size_t iterations) {
  gmc_learner_options options;
  gmc_learner *learner = NULL;
  gmc_learned_grasp grasps[8];
  size_t count = 0;
  CHECK_OK(gmc_learner_options_default(&options));
  options.algorithm = algorithm;
  options.burn_in = iterations == 0 ? 0 : 2;
  options.sketch_size = 20;
  options.subsample = 10;
  CHECK_OK(gmc_learner_new(shared_quality, &above, 1, &options, &learner));
  CHECK_OK(gmc_learner_run(learner, iterations, NULL, NULL));
  CHECK_OK(gmc_learner_grasps(learner, grasps, 8, &count));
  gmc_learner_free(learner);
}

static void learner_walk_0(void) { learner_with(GMC_ALGORITHM_RANDOM_WALK, 0); }
static void learner_walk_3(void) { learner_with(GMC_ALGORITHM_RANDOM_WALK, 3); }
static void learner_kameleon_3(void) { learner_with(GMC_ALGORITHM_KAMELEON, 3); }

typedef struct cycle {
  const char *name;
  void (*run)(void);
  long warm_up; /* cycles run before measuring */
  long cycles;  /* cycles measured */
  int destroys; /* destroy calls one cycle makes */
} cycle;

/* 10,000 cycles each, but for the bundled gripper (1.5 ms a cycle: its URDF and meshes are
 * built) and the bundled plate (11 ms: the surface of revolution, its BVH and mass properties),
 * which would take 15 s and 110 s; the heap bound still catches a leak of 33 and 328 bytes a
 * cycle there (a leaked plate is 4 MB). */
static const cycle CYCLE_KINDS[] = {
    {"gripper from URDF", gripper_urdf, 1000, 10000, 0},
    {"gripper, bundled", gripper_bundled, 1000, 2000, 0},
    {"gripper, failing URDF load", gripper_broken_urdf, 1000, 10000, 0},
    {"object from a mesh file", object_mesh, 1000, 10000, 0},
    {"object, bundled plate", object_bundled, 20, 200, 0},
    {"object from triangles", object_triangles, 1000, 10000, 0},
    {"built-in evaluator, outliving its object", evaluator_builtin, 1000, 10000, 0},
    {"built-in evaluator on shared handles", evaluator_builtin_shared, 1000, 10000, 0},
    {"contact-callback evaluator", evaluator_contact_callback, 1000, 10000, 1},
    {"quality-callback evaluator", evaluator_quality_callback, 1000, 10000, 1},
    {"refused evaluator registration", evaluator_refused, 1000, 10000, 1},
    {"sampler, 5 iterations", sampler, 1000, 10000, 1},
    {"random-walk learner, 0 iterations", learner_walk_0, 1000, 10000, 0},
    {"random-walk learner, 3 iterations", learner_walk_3, 1000, 10000, 0},
    {"Kameleon learner, 3 iterations", learner_kameleon_3, 1000, 10000, 0},
};

int main(void) {
  const int instrumented = GMC_UNDER_ASAN || getenv("GMC_TEST_UNDER_VALGRIND") != NULL;
  size_t kind;
  /* Read both once first: their first call faults in stdio's and the reader's own pages,
   * which would otherwise count as the first kind's growth (measured on the URDF gripper:
   * 216-264 KiB of resident set without this, 4-12 KiB with it). */
  (void)resident_bytes();
  (void)heap_in_use();
  shared_quality = quality_evaluator();
  shared_gripper = gmc_fixture_box_gripper();
  shared_cube = gmc_fixture_cube();
  for (kind = 0; kind < sizeof CYCLE_KINDS / sizeof CYCLE_KINDS[0]; kind++) {
    const cycle *c = &CYCLE_KINDS[kind];
    const long cycles = instrumented ? INSTRUMENTED_CYCLES : c->cycles;
    const long warm_up = instrumented ? 1 : c->warm_up;
    long i, before, growth, heap_before, heap_growth;
    const long destroyed_before = destroyed;
    const double started = now();
    for (i = 0; i < warm_up; i++) c->run();
    before = resident_bytes();
    heap_before = heap_in_use();
    for (i = 0; i < cycles; i++) c->run();
    growth = resident_bytes() - before;
    heap_growth = heap_in_use() - heap_before;
    printf("%-54s %5ld cycles in %5.2f s: resident %7ld KiB, grew %5ld KiB; heap grew %ld B\n", c->name, cycles,
           now() - started, before / 1024, growth / 1024, heap_growth);
    CHECK(destroyed - destroyed_before == c->destroys * (cycles + warm_up));
    if (!instrumented && growth > RSS_BOUND) {
      fprintf(stderr, "%s: the resident set grew by %ld bytes over %ld cycles (bound %ld)\n", c->name, growth,
              cycles, RSS_BOUND);
      gmc_check_failures++;
    }
    if (!instrumented && heap_growth > HEAP_BOUND) {
      fprintf(stderr, "%s: the heap in use grew by %ld bytes over %ld cycles (bound %ld)\n", c->name, heap_growth,
              cycles, HEAP_BOUND);
      gmc_check_failures++;
    }
    if (gmc_check_failures != 0) break; /* one failing kind, not 10,000 messages */
  }
  gmc_evaluator_free(shared_quality);
  gmc_gripper_free(shared_gripper);
  gmc_object_free(shared_cube);
  return gmc_check_finish("test_handle_cycles");
}
