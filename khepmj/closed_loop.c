// The evaluator's closed loop for one robot, in C: sensors, MLP, action, mj_step, until
// the goal or max_steps. It is khepmj.simulator's numpy lockstep loop written per robot
// (same sensor models, noise stream, actions and wheel commands; a reading or an MLP sum
// may differ from numpy's in its last bit, which changes an action only at a tie: see
// docs/MODEL.md), so that MuJoCo's own thread pool (mjb_apply) runs whole episodes with
// no Python between control steps. Built and loaded by khepmj/native.py.

#include <math.h>
#include <stdint.h>
#include <string.h>

#include <mujoco/mjbatch.h>
#include <mujoco/mujoco.h>

#define N_SENSORS 8
#define N_INPUTS 17
#define N_HIDDEN 17
#define N_CHANNELS 18  // noise uniforms per control step: 8 IR, 8 light, 2 motors
#define MAX_IR_EDGES 16
#define MAX_JUMP_M 0.1  // no control step moves the robot 100 mm: a larger jump is MuJoCo's reset

typedef struct {
  // world
  int base_qpos;                   // qpos address of the robot's free joint
  int substeps;                    // physics steps per control step
  int nlamp;
  int range_adr[N_SENSORS];        // sensordata addresses of the 8 rangefinders
  double sensor_pos_mm[N_SENSORS][2];
  double sensor_angle[N_SENSORS];
  const double* lamps_mm;          // (nlamp, 2)
  double goal_mm[2];
  // sensor and motor models (khepmj/sensors.py, khepmj/motion.py)
  int n_ir_edges;
  double ir_edges_mm[MAX_IR_EDGES];      // the IR step curve: counts[i] for edges[i-1] < d <= edges[i]
  double ir_counts[MAX_IR_EDGES + 1];
  double ir_range_mm, ir_max, ir_dark_levels;
  double light_dark, light_min, light_range_mm, light_half_angle, light_depth, sensor_reach_mm;
  double wheel_speed;              // rad/s
  // the run
  int max_steps;
  int noisy;
  double goal_radius_mm;
  const double* genomes;           // (G, 323): W_in (17 x 17, input-major), W_out (17 x 2)
  const int64_t* genome;           // per simulation: its row in genomes
  const uint64_t* key;             // per simulation: its noise key (khepmj.noise.job_keys)
  const double* qpos0;             // per simulation: (nq) start
  int nq;
  // results, per simulation
  int64_t* steps;
  double* final_xy_m;              // (n, 2): the robot's qpos x, y when it stopped
  double* path;                    // (n, max_steps + 1, 7): qpos of the free joint each step, or NULL
  int8_t* unstable;                // 1 where the physics blew up (MuJoCo reset the simulation)
} Episodes;

static const uint64_t GOLDEN = 0x9E3779B97F4A7C15ULL;

static uint64_t mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// the IR step curve (numpy.searchsorted(edges, d, side="left") picks the step)
static double ir_step(const Episodes* e, double d) {
  int i = 0;
  while (i < e->n_ir_edges && d > e->ir_edges_mm[i]) i++;
  return e->ir_counts[i];
}

// numpy's float remainder: the sign of the divisor
static double remainder_py(double a, double b) {
  double r = fmod(a, b);
  if (r != 0.0) {
    if ((b < 0.0) != (r < 0.0)) r += b;
  } else {
    r = copysign(0.0, b);
  }
  return r;
}

static double sigmoid(double z) { return 1.0 / (1.0 + exp(-z)); }

static double heading_of(const double* q) {  // q: the free joint's qpos (x y z w qx qy qz)
  double w = q[3], qx = q[4], qy = q[5], qz = q[6];
  return atan2(2.0 * (w * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

// the paper's actions as wheel speed targets, with Khepera Simulator 2.0's motor noise: one
// factor a step on the whole command, U[0.9, 1.1] for a translation and, for a turn, the
// mean of the two U[0.95, 1.05] that simulator draws for the two halves of its turn
// (khepmj.controller.wheel_speeds: the same products in the same order)
static void motor_command(const Episodes* e, int first_high, int second_high, const double* u, double ctrl[2]) {
  double left = first_high ? 1.0 : -1.0, right = second_high ? 1.0 : -1.0;
  ctrl[0] = left * e->wheel_speed;
  ctrl[1] = right * e->wheel_speed;
  if (e->noisy) {
    double factor = first_high != second_high ? 0.95 + 0.05 * (u[0] + u[1]) : 0.9 + 0.2 * u[0];
    ctrl[0] = ctrl[0] * factor;
    ctrl[1] = ctrl[1] * factor;
  }
}

// wheel speed targets (left, right) for one control step from this state's readings
static void control(const Episodes* e, const mjData* d, const double* w, uint64_t key, int step,
                    double x, double y, const double* q, double ctrl[2]) {
  double u[N_CHANNELS];
  if (e->noisy) {
    for (int c = 0; c < N_CHANNELS; c++) {
      uint64_t counter = (uint64_t)step * N_CHANNELS + (uint64_t)c;
      u[c] = (double)(mix(key + (counter + 1) * GOLDEN) >> 11) * (1.0 / 9007199254740992.0);
    }
  }
  double in[N_INPUTS];
  for (int k = 0; k < N_SENSORS; k++) {  // IR counts
    double dist = d->sensordata[e->range_adr[k]] * 1000.0;
    int sensed = dist >= 0.0 && dist <= e->ir_range_mm;
    double counts = sensed ? ir_step(e, dist) : 0.0;
    double ir;
    if (!e->noisy) {
      ir = sensed ? counts : 0.0;
    } else if (sensed && counts > 0.0) {
      ir = fmin(counts * (0.9 + 0.2 * u[k]), e->ir_max);
    } else {
      ir = floor(u[k] * e->ir_dark_levels);
    }
    in[k] = ir / 1023.0;
  }
  double light[N_SENSORS];
  for (int k = 0; k < N_SENSORS; k++) light[k] = e->light_dark;
  int near = 0;
  for (int l = 0; l < e->nlamp; l++) {
    near |= hypot(x - e->lamps_mm[2 * l], y - e->lamps_mm[2 * l + 1]) < e->light_range_mm + e->sensor_reach_mm;
  }
  if (near) {  // the heading is needed only for the light geometry
    double heading = heading_of(q);
    double c = cos(heading), s = sin(heading);
    for (int k = 0; k < N_SENSORS; k++) {
      double px = x + c * e->sensor_pos_mm[k][0] - s * e->sensor_pos_mm[k][1];
      double py = y + s * e->sensor_pos_mm[k][0] + c * e->sensor_pos_mm[k][1];
      double facing = heading + e->sensor_angle[k];
      double dim = 0.0;
      for (int l = 0; l < e->nlamp; l++) {
        double dx = e->lamps_mm[2 * l] - px, dy = e->lamps_mm[2 * l + 1] - py;
        double dl = hypot(dx, dy);
        double angle = remainder_py(atan2(dy, dx) - facing + M_PI, 2 * M_PI) - M_PI;
        if (dl < e->light_range_mm && fabs(angle) < e->light_half_angle) {
          dim += cos(1.5 * angle) * (e->light_range_mm - dl) / e->light_range_mm * e->light_depth;
        }
      }
      light[k] = fmax(e->light_dark - dim, e->light_min);
    }
  }
  for (int k = 0; k < N_SENSORS; k++) {
    double l = e->noisy ? light[k] * (0.95 + 0.1 * u[N_SENSORS + k]) : light[k];
    in[N_SENSORS + k] = (500.0 - l) / 450.0;
  }
  in[N_INPUTS - 1] = 1.0;
  // the MLP: 17 sigmoid hidden units, 2 sigmoid outputs
  const double* w_in = w;
  const double* w_out = w + N_INPUTS * N_HIDDEN;
  // inputs in the outer loop: each unit still sums its terms in input order, but the 17
  // sums are independent chains that the CPU overlaps
  double hidden[N_HIDDEN] = {0.0}, z_out[2] = {0.0, 0.0};
  for (int i = 0; i < N_INPUTS; i++) {
    for (int j = 0; j < N_HIDDEN; j++) hidden[j] += in[i] * w_in[i * N_HIDDEN + j];
  }
  for (int j = 0; j < N_HIDDEN; j++) {
    double h = sigmoid(hidden[j]);
    z_out[0] += h * w_out[j * 2];
    z_out[1] += h * w_out[j * 2 + 1];
  }
  int high[2] = {sigmoid(z_out[0]) > 0.5, sigmoid(z_out[1]) > 0.5};
  // the paper's actions: both high forward, both low back, first high turn right, second high turn left
  motor_command(e, high[0], high[1], u + 2 * N_SENSORS, ctrl);
}

// mjfBatchFunc: one whole episode of simulation `sim`
static void episode(const mjModel* m, mjData* d, int sim, void* arg) {
  const Episodes* e = (const Episodes*)arg;
  const double* w = e->genomes + e->genome[sim] * (N_INPUTS * N_HIDDEN + N_HIDDEN * 2);
  const double* q = d->qpos + e->base_qpos;
  double* path = e->path ? e->path + (size_t)sim * (e->max_steps + 1) * 7 : NULL;
  memcpy(d->qpos, e->qpos0 + (size_t)sim * e->nq, sizeof(double) * e->nq);
  mju_zero(d->qvel, m->nv);
  d->time = 0.0;
  mj_forward(m, d);  // the sensors at the start
  int step = 0, unstable = 0;
  for (;; step++) {
    if (path) memcpy(path + (size_t)step * 7, q, sizeof(double) * 7);
    double x = q[0] * 1000.0, y = q[1] * 1000.0;
    double dist = hypot(x - e->goal_mm[0], y - e->goal_mm[1]);
    if (unstable || dist < e->goal_radius_mm || step >= e->max_steps) break;
    double ctrl[2];
    control(e, d, w, e->key[sim], step, x, y, q, ctrl);
    d->ctrl[0] = ctrl[0];
    d->ctrl[1] = ctrl[1];
    double time = d->time, x0 = q[0], y0 = q[1];
    // mj_step leaves the sensors of the state it started from, as the lockstep loop reads them
    for (int k = 0; k < e->substeps; k++) mj_step(m, d);
    // MuJoCo resets a simulation that blew up (time goes back, the robot jumps): the
    // lockstep loop's test (khepmj.simulator.blew_up), in the same arithmetic
    unstable = !(d->time > time) || !(fabs(q[0] - x0) <= MAX_JUMP_M) || !(fabs(q[1] - y0) <= MAX_JUMP_M);
  }
  e->unstable[sim] = (int8_t)unstable;
  e->steps[sim] = step;
  e->final_xy_m[2 * sim] = q[0];
  e->final_xy_m[2 * sim + 1] = q[1];
}

// Run n episodes on a batch of nthread threads; returns the number of simulations that
// failed (0 on success), or -1 when the batch could not be made (message in error).
int khepmj_episodes(const mjModel* m, int n, int nthread, Episodes* e, char* error, int error_sz) {
  mjBatchConfig config;
  mjb_defaultConfig(&config);
  config.nthread = nthread;
  mjBatch* b = mjb_makeBatch(m, n, &config, error, error_sz);
  if (!b) return -1;
  int failed = mjb_apply(b, NULL, 0, episode, e, 0);
  if (failed) {
    const int* status = mjb_status(b);
    for (int i = 0; i < n; i++) {
      if (status[i]) {
        strncpy(error, mjb_error(b, i), error_sz - 1);
        error[error_sz - 1] = 0;
        break;
      }
    }
  }
  mjb_deleteBatch(b);
  return failed;
}
