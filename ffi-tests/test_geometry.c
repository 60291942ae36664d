/* The geometry a contact callback needs, through the C API: each link's collision shapes and
 * meshes, each joint's frame, and an object's welded surface, copied into caller arrays with
 * the BUFFER_TOO_SMALL convention. GMC_TEST_DATA is the folder of ffi-tests/data. */
#include <stdint.h>

#include "gmc_check.h"

#ifndef GMC_TEST_DATA
#error "GMC_TEST_DATA must name the ffi-tests/data folder"
#endif

static void check_pose(const gmc_pose *pose, double x, double y, double z, double w, double qx, double qy,
                       double qz) {
  CHECK_NEAR(pose->position[0], x, 1e-15);
  CHECK_NEAR(pose->position[1], y, 1e-15);
  CHECK_NEAR(pose->position[2], z, 1e-15);
  CHECK_NEAR(pose->orientation[0], w, 1e-12);
  CHECK_NEAR(pose->orientation[1], qx, 1e-12);
  CHECK_NEAR(pose->orientation[2], qy, 1e-12);
  CHECK_NEAR(pose->orientation[3], qz, 1e-12);
}

/* The box gripper: boxes, no collision on the TCP, prismatic joint frames. */
static void box_gripper(void) {
  const gmc_gripper *gripper = NULL;
  gmc_collision_shape shapes[2];
  gmc_joint_frame frame;
  gmc_joint_info joint;
  size_t count = 99, links = 0, joints = 0, i;
  char name[32];

  CHECK_OK(gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", NULL, &gripper));
  CHECK_OK(gmc_gripper_counts(gripper, &links, &joints, NULL));
  for (i = 0; i < links; i++) {
    size_t length = 0;
    CHECK_OK(gmc_gripper_link_name(gripper, i, name, sizeof name, &length));
    CHECK_OK(gmc_gripper_link_collisions(gripper, i, shapes, 2, &count));
    if (strcmp(name, "palm") == 0) {
      CHECK(count == 1 && shapes[0].kind == GMC_SHAPE_BOX);
      CHECK(shapes[0].dimensions[0] == 0.1 && shapes[0].dimensions[1] == 0.12 && shapes[0].dimensions[2] == 0.02);
      check_pose(&shapes[0].origin, 0, 0, 0, 1, 0, 0, 0);
      CHECK(shapes[0].mesh_vertex_count == 0 && shapes[0].mesh_triangle_count == 0);
    } else if (strcmp(name, "tcp") == 0) {
      CHECK(count == 0);
      CHECK_OK(gmc_gripper_link_collisions(gripper, i, NULL, 0, &count));
    } else {
      CHECK(count == 1 && shapes[0].kind == GMC_SHAPE_BOX && shapes[0].dimensions[2] == 0.05);
      check_pose(&shapes[0].origin, 0, 0.005, 0, 1, 0, 0, 0);
    }
  }
  /* The count alone (no room: BUFFER_TOO_SMALL), then a buffer too small: the count is
   * written, nothing is copied. A link without shapes needs no room. */
  CHECK_STATUS(gmc_gripper_link_collisions(gripper, 0, NULL, 0, &count), GMC_STATUS_BUFFER_TOO_SMALL, "shapes");
  CHECK(count == 1);
  shapes[0].kind = 77;
  count = 0;
  CHECK_STATUS(gmc_gripper_link_collisions(gripper, 0, shapes, 0, &count), GMC_STATUS_BUFFER_TOO_SMALL, "shapes");
  CHECK(count == 1 && shapes[0].kind == 77);
  CHECK_STATUS(gmc_gripper_link_collisions(gripper, 0, NULL, 1, &count), GMC_STATUS_NULL_POINTER, "shapes");
  CHECK_STATUS(gmc_gripper_link_collisions(gripper, 0, shapes, 1, NULL), GMC_STATUS_NULL_POINTER, "out_count");
  CHECK_STATUS(gmc_gripper_link_collisions(gripper, links, shapes, 1, &count), GMC_STATUS_INVALID_ARGUMENT, "link");
  CHECK_STATUS(gmc_gripper_link_collisions(NULL, 0, shapes, 1, &count), GMC_STATUS_NULL_POINTER, "gripper");

  for (i = 0; i < joints; i++) {
    size_t length = 0;
    CHECK_OK(gmc_gripper_joint_name(gripper, i, name, sizeof name, &length));
    CHECK_OK(gmc_gripper_joint(gripper, i, &joint));
    CHECK_OK(gmc_gripper_joint_frame(gripper, i, &frame));
    if (strcmp(name, "right_joint") == 0) {
      /* rpy = (0, 0, π): a half turn about z. */
      check_pose(&frame.origin, 0, 0, 0.045, 0, 0, 0, 1);
      CHECK(frame.axis[0] == 0.0 && frame.axis[1] == 1.0 && frame.axis[2] == 0.0);
    } else if (strcmp(name, "left_joint") == 0) {
      check_pose(&frame.origin, 0, 0, 0.045, 1, 0, 0, 0);
      CHECK(frame.axis[1] == 1.0);
    }
  }
  CHECK_STATUS(gmc_gripper_joint_frame(gripper, joints, &frame), GMC_STATUS_INVALID_ARGUMENT, "joint");
  CHECK_STATUS(gmc_gripper_joint_frame(gripper, 0, NULL), GMC_STATUS_NULL_POINTER, "out");
  CHECK_STATUS(gmc_gripper_collision_mesh(gripper, 0, 0, NULL, 0, NULL, 0, &count, &count),
               GMC_STATUS_INVALID_ARGUMENT, "not a mesh");
  gmc_gripper_free(gripper);
}

/* Cylinder, sphere, capsule and mesh, and a revolute joint with an axis to normalise. */
static void shape_kinds(void) {
  const gmc_gripper *gripper = NULL;
  gmc_collision_shape shapes[2];
  gmc_joint_frame frame;
  size_t count = 0, vertex_count = 0, triangle_count = 0, base, tip, i, links = 0;
  double vertices[12];
  uint32_t indices[12];
  char name[32];
  const double half = sqrt(0.5);

  gmc_gripper_options options;
  const gmc_closing_joint hinge = {"hinge", 0, -1.0, 1.0};

  CHECK_OK(gmc_gripper_options_default(&options));
  options.frame_link = "base";
  options.closing_joints = &hinge;
  options.closing_joint_count = 1;
  CHECK_OK(gmc_gripper_load_urdf(GMC_TEST_DATA "/shapes.urdf", &options, &gripper));
  CHECK_OK(gmc_gripper_counts(gripper, &links, NULL, NULL));
  base = tip = links;
  for (i = 0; i < links; i++) {
    size_t length = 0;
    CHECK_OK(gmc_gripper_link_name(gripper, i, name, sizeof name, &length));
    if (strcmp(name, "base") == 0) base = i;
    if (strcmp(name, "tip") == 0) tip = i;
  }
  CHECK(base < links && tip < links);

  CHECK_OK(gmc_gripper_link_collisions(gripper, base, shapes, 2, &count));
  CHECK(count == 2);
  CHECK(shapes[0].kind == GMC_SHAPE_CYLINDER && shapes[0].dimensions[0] == 0.01 && shapes[0].dimensions[1] == 0.04);
  /* The URDF origin itself (the cylinder along its z), a quarter turn about x. */
  check_pose(&shapes[0].origin, 0.1, 0, 0, half, half, 0, 0);
  CHECK(shapes[1].kind == GMC_SHAPE_SPHERE && shapes[1].dimensions[0] == 0.03 && shapes[1].dimensions[1] == 0.0);
  check_pose(&shapes[1].origin, 0, 0.2, 0, 1, 0, 0, 0);

  CHECK_OK(gmc_gripper_link_collisions(gripper, tip, shapes, 2, &count));
  CHECK(count == 2);
  CHECK(shapes[0].kind == GMC_SHAPE_CAPSULE && shapes[0].dimensions[0] == 0.005 && shapes[0].dimensions[1] == 0.02);
  CHECK(shapes[1].kind == GMC_SHAPE_MESH && shapes[1].mesh_vertex_count == 4 && shapes[1].mesh_triangle_count == 4);
  check_pose(&shapes[1].origin, 0, 0, 0.3, 1, 0, 0, 0);

  /* The mesh: too small for the triangles, then whole; scaled by 2 in the shape frame. */
  vertices[0] = -1.0;
  CHECK_STATUS(gmc_gripper_collision_mesh(gripper, tip, 1, vertices, 4, indices, 3, &vertex_count, &triangle_count),
               GMC_STATUS_BUFFER_TOO_SMALL, "indices");
  CHECK(vertex_count == 4 && triangle_count == 4 && vertices[0] == -1.0);
  CHECK_OK(gmc_gripper_collision_mesh(gripper, tip, 1, vertices, 4, indices, 4, &vertex_count, &triangle_count));
  {
    double largest = 0.0, sum = 0.0;
    for (i = 0; i < 12; i++) {
      largest = fmax(largest, vertices[i]);
      sum += vertices[i];
      CHECK(indices[i] < 4);
    }
    /* Mesh files are read in single precision. */
    CHECK_NEAR(largest, 0.02, 1e-8);
    CHECK_NEAR(sum, 0.06, 1e-8);
  }
  CHECK_STATUS(gmc_gripper_collision_mesh(gripper, tip, 2, vertices, 4, indices, 4, &vertex_count, &triangle_count),
               GMC_STATUS_INVALID_ARGUMENT, "shape");

  CHECK_OK(gmc_gripper_joint_frame(gripper, 0, &frame));
  check_pose(&frame.origin, 0, 0, 0.5, 1, 0, 0, 0);
  CHECK(frame.axis[0] == 0.0 && frame.axis[1] == 0.0 && frame.axis[2] == 1.0);
  gmc_gripper_free(gripper);
}

/* A cube given with duplicated corners: the object hands back its welded surface. */
static void object_mesh(void) {
  static const double h = 0.02;
  double soup[108], vertices[24];
  uint32_t soup_indices[36], indices[36];
  static const uint32_t faces[36] = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                                     2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  const gmc_object *object = NULL;
  gmc_object_info info;
  size_t vertex_count = 0, triangle_count = 0, i, k;

  for (i = 0; i < 36; i++) {
    soup[3 * i + 0] = (faces[i] & 1) ? h : -h;
    soup[3 * i + 1] = (faces[i] & 2) ? h : -h;
    soup[3 * i + 2] = (faces[i] & 4) ? h : -h;
    soup_indices[i] = (uint32_t)i;
  }
  CHECK_OK(gmc_object_from_triangles(soup, 36, soup_indices, 12, NULL, &object));
  CHECK_OK(gmc_object_properties(object, &info));

  CHECK_STATUS(gmc_object_mesh(object, NULL, 0, NULL, 0, &vertex_count, &triangle_count),
               GMC_STATUS_BUFFER_TOO_SMALL, "vertices");
  CHECK(vertex_count == 8 && triangle_count == 12);
  CHECK(vertex_count == info.vertex_count && triangle_count == info.triangle_count);
  indices[0] = 99;
  CHECK_STATUS(gmc_object_mesh(object, vertices, 7, indices, 12, &vertex_count, &triangle_count),
               GMC_STATUS_BUFFER_TOO_SMALL, "vertices");
  CHECK(vertex_count == 8 && indices[0] == 99);
  CHECK_STATUS(gmc_object_mesh(object, NULL, 8, indices, 12, &vertex_count, &triangle_count), GMC_STATUS_NULL_POINTER,
               "vertices");
  CHECK_STATUS(gmc_object_mesh(object, vertices, 8, indices, 12, NULL, &triangle_count), GMC_STATUS_NULL_POINTER,
               "out_vertex_count");
  CHECK_STATUS(gmc_object_mesh(NULL, vertices, 8, indices, 12, &vertex_count, &triangle_count),
               GMC_STATUS_NULL_POINTER, "object");
  CHECK_OK(gmc_object_mesh(object, vertices, 8, indices, 12, &vertex_count, &triangle_count));
  /* Every corner of the cube once, and each triangle's corners those of the input triangle. */
  for (i = 0; i < 8; i++) {
    for (k = 0; k < 3; k++) CHECK(fabs(vertices[3 * i + k]) == h);
  }
  for (i = 0; i < 36; i++) {
    const uint32_t v = indices[i];
    CHECK(v < 8);
    if (v < 8) {
      for (k = 0; k < 3; k++) CHECK(vertices[3 * v + k] == soup[3 * i + k]);
    }
  }
  gmc_object_free(object);
}

int main(void) {
  box_gripper();
  shape_kinds();
  object_mesh();
  if (gmc_check_failures) {
    fprintf(stderr, "%d check(s) failed\n", gmc_check_failures);
    return 1;
  }
  return 0;
}
