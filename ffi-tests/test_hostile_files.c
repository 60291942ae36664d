/* Truncated, malformed and hostile URDF and mesh files through gmc_gripper_load_urdf and
 * gmc_object_load_mesh (issue 7): the corpus of tests/data/hostile (also read by the Rust test
 * tests/hostile_files.rs), and files too large to commit, generated into GMC_TEST_SCRATCH: a
 * URDF and a COLLADA file nested 100,000 elements deep, and a sparse mesh file over 1 GiB.
 * Each must fail with its status and a message naming the file and the fault, fast and without
 * crashing, after which a good file still loads. */
#include <stdint.h>

#include "gmc_bad_input.h"

#ifndef GMC_HOSTILE_DATA
#error "GMC_HOSTILE_DATA must name the tests/data/hostile folder"
#endif
#ifndef GMC_TEST_SCRATCH
#error "GMC_TEST_SCRATCH must name a folder the test may write to"
#endif

typedef enum loader { GRIPPER, OBJECT } loader;

typedef struct hostile_case {
  const char *file; /* in GMC_HOSTILE_DATA */
  loader load;
  gmc_status expected;
  const char *reason; /* the message names the file and this */
} hostile_case;

static const hostile_case CASES[] = {
    {"garbage.stl", OBJECT, GMC_STATUS_PARSE_ERROR, "binary STL header announces"},
    {"garbage.obj", OBJECT, GMC_STATUS_PARSE_ERROR, "no (non-degenerate) triangles"},
    {"garbage.dae", OBJECT, GMC_STATUS_PARSE_ERROR, "malformed"},
    {"garbage.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "not UTF-8 text"},
    {"empty.stl", OBJECT, GMC_STATUS_PARSE_ERROR, "too short for a binary STL"},
    {"empty.obj", OBJECT, GMC_STATUS_PARSE_ERROR, "no (non-degenerate) triangles"},
    {"empty.dae", OBJECT, GMC_STATUS_PARSE_ERROR, "malformed"},
    {"empty.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "malformed"},
    {"stl_claims_1gib.stl", OBJECT, GMC_STATUS_PARSE_ERROR, "announces 21474836 triangles"},
    {"stl_claims_2pow32_triangles.stl", OBJECT, GMC_STATUS_PARSE_ERROR, "announces 4294967295 triangles"},
    {"stl_shorter_than_header.stl", OBJECT, GMC_STATUS_PARSE_ERROR, "too short for a binary STL"},
    {"stl_ascii_truncated.stl", OBJECT, GMC_STATUS_PARSE_ERROR, "malformed"},
    {"obj_index_out_of_range.obj", OBJECT, GMC_STATUS_PARSE_ERROR, "face index out of bounds"},
    {"obj_negative_index.obj", OBJECT, GMC_STATUS_PARSE_ERROR, "face index out of bounds"},
    {"obj_zero_index.obj", OBJECT, GMC_STATUS_PARSE_ERROR, "face index out of bounds"},
    {"obj_nan_vertex.obj", OBJECT, GMC_STATUS_PARSE_ERROR, "NaN or infinite"},
    {"obj_infinite_vertex.obj", OBJECT, GMC_STATUS_PARSE_ERROR, "NaN or infinite"},
    {"obj_no_faces.obj", OBJECT, GMC_STATUS_PARSE_ERROR, "no (non-degenerate) triangles"},
    {"dae_truncated.dae", OBJECT, GMC_STATUS_PARSE_ERROR, "malformed"},
    {"dae_mismatched_tags.dae", OBJECT, GMC_STATUS_PARSE_ERROR, "malformed"},
    {"urdf_truncated.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "malformed"},
    {"urdf_not_a_robot.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "no links"},
    {"urdf_missing_mesh.urdf", GRIPPER, GMC_STATUS_IO_ERROR, "meshes/no_such_finger.stl"},
    /* Resolved as written, `..` and all, and reported with the path tried. */
    {"urdf_escaping_missing_mesh.urdf", GRIPPER, GMC_STATUS_IO_ERROR, "hostile/../../escaped/no_such_finger.stl"},
    {"urdf_garbage_mesh.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "garbage.stl"},
    {"urdf_lying_stl_mesh.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "announces 4294967295 triangles"},
    {"urdf_unknown_link.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "unknown child link `ghost`"},
    {"urdf_cycle.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "loop"},
    {"urdf_detached_cycle.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "loop"},
    {"urdf_nan_origin.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "NaN or infinite"},
    {"urdf_infinite_box.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "box size"},
    {"urdf_mimic_cycle.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "cycle"},
    {"no_such_file.urdf", GRIPPER, GMC_STATUS_IO_ERROR, "cannot read"},
    {"no_such_file.stl", OBJECT, GMC_STATUS_IO_ERROR, "cannot read"},
};

/* Loads `path` with `load`, freeing what loads; the status. */
static gmc_status load_file(const char *path, loader load) {
  const gmc_gripper *gripper = NULL;
  const gmc_object *object = NULL;
  gmc_status status;
  if (load == GRIPPER) {
    status = gmc_gripper_load_urdf(path, NULL, &gripper);
    gmc_gripper_free(gripper);
  } else {
    status = gmc_object_load_mesh(path, NULL, &object);
    gmc_object_free(object);
  }
  return status;
}

/* Loading `path` gives `expected` with a message naming `name` and `reason`; then good files
 * still load. */
static void check_load(const char *path, const char *name, loader load, gmc_status expected, const char *reason) {
  gmc_status status = load_file(path, load);
  const char *message = gmc_check_last_error();
  if (status != expected ||
      (expected != GMC_STATUS_OK && (strstr(message, name) == NULL || strstr(message, reason) == NULL))) {
    fprintf(stderr, "%s: status %d (%s), expected %d naming \"%s\"; message: %s\n", name, (int)status,
            gmc_status_str(status), (int)expected, reason, message);
    gmc_check_failures++;
  }
  gmc_gripper_free(gmc_fixture_box_gripper());
  gmc_object_free(bad_input_object());
}

static void committed_corpus(void) {
  char path[512];
  size_t i;
  for (i = 0; i < sizeof CASES / sizeof CASES[0]; i++) {
    snprintf(path, sizeof path, "%s/%s", GMC_HOSTILE_DATA, CASES[i].file);
    check_load(path, CASES[i].file, CASES[i].load, CASES[i].expected, CASES[i].reason);
  }
  /* A mesh path that leaves the URDF's folder and exists is loaded from there. */
  check_load(GMC_HOSTILE_DATA "/urdf_escaping_mesh.urdf", "urdf_escaping_mesh.urdf", GRIPPER, GMC_STATUS_OK, "");
}

#define DEPTH 100000

/* Writes `prefix`, `DEPTH` nested `<element>`s, their closing tags and `suffix` into `path`. */
static void write_nested(const char *path, const char *prefix, const char *element, const char *suffix) {
  FILE *file = fopen(path, "w");
  int i;
  CHECK(file != NULL);
  if (file == NULL) return;
  fputs(prefix, file);
  for (i = 0; i < DEPTH; i++) fprintf(file, "<%s>", element);
  for (i = 0; i < DEPTH; i++) fprintf(file, "</%s>", element);
  fputs(suffix, file);
  CHECK(fclose(file) == 0);
}

static void generated_files(void) {
  const char *deep_urdf = GMC_TEST_SCRATCH "/test_hostile_files_deep.urdf";
  const char *deep_dae = GMC_TEST_SCRATCH "/test_hostile_files_deep.dae";
  const char *huge_stl = GMC_TEST_SCRATCH "/test_hostile_files_huge.stl";
  FILE *file;

  write_nested(deep_urdf, "<?xml version=\"1.0\"?>\n<robot name=\"deep\"><link name=\"palm\">", "x",
               "</link></robot>\n");
  check_load(deep_urdf, "test_hostile_files_deep.urdf", GRIPPER, GMC_STATUS_PARSE_ERROR, "deep");
  write_nested(deep_dae, "<?xml version=\"1.0\"?>\n<COLLADA version=\"1.4.1\">", "node", "</COLLADA>\n");
  check_load(deep_dae, "test_hostile_files_deep.dae", OBJECT, GMC_STATUS_PARSE_ERROR, "deep");

  /* A sparse file of 1 GiB + 1 byte: refused from its size, before reading. */
  file = fopen(huge_stl, "wb");
  CHECK(file != NULL);
  if (file != NULL) {
    CHECK(fseek(file, 1L << 30, SEEK_SET) == 0);
    CHECK(fputc(0, file) == 0);
    CHECK(fclose(file) == 0);
    check_load(huge_stl, "test_hostile_files_huge.stl", OBJECT, GMC_STATUS_IO_ERROR, "more than the");
  }
  CHECK(remove(deep_urdf) == 0 && remove(deep_dae) == 0 && remove(huge_stl) == 0);
}

int main(void) {
  committed_corpus();
  generated_files();
  return gmc_check_finish("test_hostile_files");
}
