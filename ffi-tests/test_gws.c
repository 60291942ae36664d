/* gmc_gws_evaluate through the C API: closed-form cases, the two methods agreeing, and every
 * error path naming the contact or field. */
#include <stdint.h>

#include "gmc_check.h"

/* Six contacts on the unit sphere at ±x, ±y, ±z, normals pointing to the centre. */
static void sphere_contacts(gmc_contact contacts[6]) {
  int i, axis;
  for (i = 0; i < 6; i++) {
    axis = i / 2;
    memset(&contacts[i], 0, sizeof contacts[i]);
    contacts[i].point[axis] = (i % 2 == 0) ? 1.0 : -1.0;
    contacts[i].normal[axis] = -contacts[i].point[axis];
  }
}

static void closed_form_cases(void) {
  gmc_gws_params params;
  gmc_gws_result fast, hull;
  gmc_contact contacts[6];
  CHECK_OK(gmc_gws_params_default(&params));
  CHECK(params.struct_size == sizeof(gmc_gws_params));
  CHECK(params.method == GMC_GWS_METHOD_FAST);
  sphere_contacts(contacts);

  /* Two antipodal point contacts never give force closure, whatever the friction. */
  params.friction = 1.0;
  CHECK_OK(gmc_gws_evaluate(contacts, 2, &params, &fast));
  CHECK(fast.epsilon == 0.0);
  CHECK(!fast.force_closure);

  /* No contact at all is valid: ε = 0. */
  CHECK_OK(gmc_gws_evaluate(NULL, 0, &params, &fast));
  CHECK(fast.epsilon == 0.0 && fast.rank == 0);

  /* The symmetric six-contact grasp holds; both methods give the same ε. */
  params.friction = 0.5;
  CHECK_OK(gmc_gws_evaluate(contacts, 6, &params, &fast));
  params.method = GMC_GWS_METHOD_HULL;
  CHECK_OK(gmc_gws_evaluate(contacts, 6, &params, &hull));
  CHECK(fast.force_closure && hull.force_closure);
  CHECK(fast.rank == 6 && hull.rank == 6);
  CHECK(fast.epsilon > 0.0);
  CHECK_NEAR(fast.epsilon, hull.epsilon, 1e-9 * hull.epsilon);
  CHECK_NEAR(hull.min_signed_distance, hull.epsilon, 1e-12);
  /* Only the hull method builds the hull. */
  CHECK(isnan(fast.volume) && fast.facet_count == 0);
  CHECK(hull.volume > 0.0 && hull.facet_count > 0);

  /* Without friction six normal forces through the centre cannot resist torque: ε = 0. */
  params.friction = 0.0;
  CHECK_OK(gmc_gws_evaluate(contacts, 6, &params, &hull));
  CHECK(hull.epsilon == 0.0 && !hull.force_closure);
}

static void error_paths(void) {
  gmc_gws_params params, bad;
  gmc_gws_result out, untouched;
  gmc_contact contacts[6];
  CHECK_OK(gmc_gws_params_default(&params));
  sphere_contacts(contacts);
  memset(&out, 0x5A, sizeof out);
  untouched = out;

  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &params, NULL), GMC_STATUS_NULL_POINTER, "`out`");
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, NULL, &out), GMC_STATUS_NULL_POINTER, "`params`");
  CHECK_STATUS(gmc_gws_evaluate(NULL, 3, &params, &out), GMC_STATUS_NULL_POINTER, "`contacts`");
  CHECK_STATUS(gmc_gws_params_default(NULL), GMC_STATUS_NULL_POINTER, "`params`");

  contacts[2].point[1] = NAN;
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &params, &out), GMC_STATUS_INVALID_ARGUMENT, "contact 2");
  sphere_contacts(contacts);
  contacts[4].normal[2] = INFINITY;
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &params, &out), GMC_STATUS_INVALID_ARGUMENT, "contact 4");
  sphere_contacts(contacts);
  contacts[5].normal[2] = 0.5; /* length 0.5 */
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &params, &out), GMC_STATUS_INVALID_ARGUMENT, "contact 5: normal");
  contacts[5].normal[2] = 0.0; /* zero normal */
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &params, &out), GMC_STATUS_INVALID_ARGUMENT, "contact 5: normal");
  sphere_contacts(contacts);
  /* Finite, but 2e154 m from the torque reference: its wrench is past GMC_GWS_MAX_WRENCH_NORM
   * (found by the gws_evaluate fuzz target, where the rank's SVD never converged). */
  contacts[1].point[0] = -2.0e154;
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &params, &out), GMC_STATUS_INVALID_ARGUMENT,
               "contact 1: its wrench is longer than 1e12");
  sphere_contacts(contacts);

  bad = params;
  bad.friction = -0.1;
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &bad, &out), GMC_STATUS_INVALID_ARGUMENT, "friction");
  bad = params;
  bad.friction = NAN;
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &bad, &out), GMC_STATUS_INVALID_ARGUMENT, "friction");
  bad = params;
  bad.cone_edges = 2;
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &bad, &out), GMC_STATUS_INVALID_ARGUMENT, "cone");
  bad = params;
  bad.torque_scale = 0.0;
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &bad, &out), GMC_STATUS_INVALID_ARGUMENT, "torque");
  bad = params;
  bad.torque_reference[0] = INFINITY;
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &bad, &out), GMC_STATUS_INVALID_ARGUMENT, "torque_reference");
  bad = params;
  bad.torsional_friction = -1.0;
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &bad, &out), GMC_STATUS_INVALID_ARGUMENT, "torsional");
  bad = params;
  bad.method = 7;
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &bad, &out), GMC_STATUS_INVALID_ARGUMENT, "params.method");
  bad = params;
  bad.struct_size = 8;
  CHECK_STATUS(gmc_gws_evaluate(contacts, 6, &bad, &out), GMC_STATUS_INVALID_ARGUMENT, "struct_size 8");
  /* A hostile count fails on the documented bound before anything is read. */
  CHECK_STATUS(gmc_gws_evaluate(contacts, SIZE_MAX / 2, &params, &out), GMC_STATUS_INVALID_ARGUMENT,
               "GMC_GWS_MAX_WRENCHES");
  CHECK(memcmp(&out, &untouched, sizeof out) == 0);

  /* A caller built against the first layout (no `method` field) gets the fast method. */
  bad = params;
  bad.struct_size = (uint32_t)offsetof(gmc_gws_params, method);
  bad.method = 99; /* beyond the declared size: ignored */
  CHECK_OK(gmc_gws_evaluate(contacts, 6, &bad, &out));
  CHECK(out.force_closure && isnan(out.volume));
}

int main(void) {
  closed_form_cases();
  error_paths();
  return gmc_check_finish("test_gws");
}
