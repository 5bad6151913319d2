// The evaluator's closed loop for one robot, in C: sensors, MLP, action, mj_step, until
// the goal or max_steps. It is khepmj.simulator's numpy lockstep loop written per robot
// (same sensor models, noise stream, actions and wheel commands; a reading or an MLP sum
// may differ from numpy's in its last bit, which changes an action only at a tie: see
// docs/MODEL.md), so that MuJoCo's own thread pool (mjb_apply) runs whole episodes with
// no Python between control steps. Built and loaded by khepmj/sim/native.py.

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
  int base_qpos;                   // qpos address of the robot's pose
  int pose_kind;                   // 0: a free joint (x y z qw qx qy qz), 1: planar (x y yaw), 2: upright (x y z yaw)
  int pose_nq;                     // 7, 3 or 4: qpos entries of the pose (recorded in path)
  int nu;                          // actuators: 2 wheels, or the planar base's 3 servos
  double action_wheels[4][2];      // (left, right) wheel directions of the paper's four actions
  double motor_map[3][2];          // actuator controls from wheel speeds (khepmj.motion.motor_map)
  int substeps;                    // physics steps per control step
  int nlamp;
  int range_adr[N_SENSORS];        // sensordata addresses of the 8 rangefinders
  double sensor_pos_mm[N_SENSORS][2];
  double sensor_angle[N_SENSORS];
  const double* lamps_mm;          // (nlamp, 2)
  double goal_mm[2];
  const double* job_lamps_mm;      // (n, nlamp, 2): each simulation's own lamps, the goal first; or NULL
  // sensor and motor models (khepmj/world/sensors.py, khepmj/world/motion.py)
  int n_ir_edges;
  double ir_edges_mm[MAX_IR_EDGES];      // the IR step curve: counts[i] for edges[i-1] < d <= edges[i]
  double ir_counts[MAX_IR_EDGES + 1];
  double ir_range_mm, ir_max, ir_dark_levels;
  double light_dark, light_min, light_range_mm, light_half_angle, light_depth, sensor_reach_mm;
  double wheel_speed;              // rad/s
  // the rangefinders' rays, cast here (the model's sensors are off) where they can see something
  int cast_rays;                   // 0: read MuJoCo's sensordata, 1: cast near obstacles, 2: cast every ray
  int site_id[N_SENSORS], site_body;
  double cutoff_m[N_SENSORS];
  double ray_reach_mm;             // a ray farther than this from every obstacle reads "nothing"
  double sensor_offset_mm;         // every sensor site lies within this of the robot's centre
  int nbox, ndisc, nplane;
  const double* boxes;             // (nbox, 6) mm: centre x, y, half sizes x, y, cos, sin of yaw
  const double* discs;             // (ndisc, 3) mm: centre x, y, radius
  const double* planes;            // (nplane, 6): a point (mm) and the unit normal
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

// wheel speed targets (left, right) for one control step from this state's readings
static double lower(double a, double b) { return a < b ? a : b; }
static double upper(double a, double b) { return a > b ? a : b; }

// Squared distance (mm^2) from a point to a box footprint (centre x, y, half sizes, cos, sin of yaw).
static double box_gap2(const double* b, double x, double y) {
  double dx = x - b[0], dy = y - b[1];
  double lx = fabs(dx * b[4] + dy * b[5]) - b[2], ly = fabs(-dx * b[5] + dy * b[4]) - b[3];
  lx = upper(lx, 0.0);
  ly = upper(ly, 0.0);
  return lx * lx + ly * ly;
}

// Squared distance (mm^2) from a point to a disc footprint (centre x, y, radius).
static double disc_gap2(const double* c, double x, double y) {
  double dx = x - c[0], dy = y - c[1], r = upper(sqrt(dx * dx + dy * dy) - c[2], 0.0);
  return r * r;
}

// Whether the ray from p (mm) along the unit vector v meets a box or disc footprint (an upright
// prism, grown by 1 mm against rounding) within reach mm: the 2D slab and disc tests of the
// ray's shadow on the floor, which is never longer than the ray.
static int box_in_reach(const double* b, const double* p, const double* v, double reach) {
  double dx = p[0] - b[0], dy = p[1] - b[1];
  double lp[2] = {dx * b[4] + dy * b[5], -dx * b[5] + dy * b[4]};
  double lv[2] = {v[0] * b[4] + v[1] * b[5], -v[0] * b[5] + v[1] * b[4]};
  double half[2] = {b[2] + 1.0, b[3] + 1.0}, t0 = 0.0, t1 = reach;
  for (int k = 0; k < 2 && t0 <= t1; k++) {
    if (fabs(lv[k]) < 1e-12) {
      if (fabs(lp[k]) > half[k]) return 0;
      continue;
    }
    double ta = (-half[k] - lp[k]) / lv[k], tb = (half[k] - lp[k]) / lv[k];
    t0 = upper(t0, lower(ta, tb));
    t1 = lower(t1, upper(ta, tb));
  }
  return t0 <= t1;
}

static int disc_in_reach(const double* c, const double* p, const double* v, double reach) {
  double fx = p[0] - c[0], fy = p[1] - c[1], vv = v[0] * v[0] + v[1] * v[1];
  double t = vv > 1e-24 ? -(fx * v[0] + fy * v[1]) / vv : 0.0;
  t = lower(upper(t, 0.0), reach);
  double qx = fx + t * v[0], qy = fy + t * v[1], grown = c[2] + 1.0;
  return qx * qx + qy * qy <= grown * grown;
}

// Whether a ray from p (mm) along the unit vector v meets a plane within reach (mm).
static int plane_in_reach(const Episodes* e, const double* p, const double* v, double reach) {
  for (int i = 0; i < e->nplane; i++) {
    const double* pl = e->planes + 6 * i;
    double h = (p[0] - pl[0]) * pl[3] + (p[1] - pl[1]) * pl[4] + (p[2] - pl[2]) * pl[5];
    double toward = -(v[0] * pl[3] + v[1] * pl[4] + v[2] * pl[5]);
    // the ray meets the plane at t = h / toward: within reach when 0 <= t <= reach (either side)
    if (h == 0.0 || (h * toward > 0.0 && fabs(h) <= reach * fabs(toward))) return 1;
  }
  return 0;
}

#define MAX_NEAR 16
#define NEAR_SLACK_MM 20.0

// The footprints near the robot's centre as it was at (x, y): the clearance to all of them,
// and those within reach + sensor offset + NEAR_SLACK_MM. The clearance shrinks at most by the
// distance moved since, and a footprint left out cannot come within reach of a sensor until
// the robot has moved NEAR_SLACK_MM.
typedef struct {
  double x, y, gap;
  int valid, everything;  // everything: too many near footprints to list: test them all
  int nbox, ndisc, box[MAX_NEAR], disc[MAX_NEAR];
} Clearance;

static void find_near(const Episodes* e, double x, double y, double around, Clearance* c) {
  double best = INFINITY, keep = (around + NEAR_SLACK_MM) * (around + NEAR_SLACK_MM);
  c->x = x, c->y = y, c->valid = 1, c->everything = 0, c->nbox = c->ndisc = 0;
  for (int i = 0; i < e->nbox; i++) {
    double g2 = box_gap2(e->boxes + 6 * i, x, y);
    best = lower(best, g2);
    if (g2 <= keep) {
      if (c->nbox == MAX_NEAR) c->everything = 1;
      else c->box[c->nbox++] = i;
    }
  }
  for (int i = 0; i < e->ndisc; i++) {
    double g2 = disc_gap2(e->discs + 3 * i, x, y);
    best = lower(best, g2);
    if (g2 <= keep) {
      if (c->ndisc == MAX_NEAR) c->everything = 1;
      else c->disc[c->ndisc++] = i;
    }
  }
  c->gap = sqrt(best);
}

// Whether the ray from site p along v can meet a footprint near the robot within reach.
static int near_in_reach(const Episodes* e, const Clearance* c, const double* p, const double* v, double reach) {
  double reach2 = reach * reach;
  int nb = c->everything ? e->nbox : c->nbox, nd = c->everything ? e->ndisc : c->ndisc;
  for (int j = 0; j < nb; j++) {
    const double* b = e->boxes + 6 * (c->everything ? j : c->box[j]);
    if (box_gap2(b, p[0], p[1]) <= reach2 && box_in_reach(b, p, v, reach)) return 1;
  }
  for (int j = 0; j < nd; j++) {
    const double* d = e->discs + 3 * (c->everything ? j : c->disc[j]);
    if (disc_gap2(d, p[0], p[1]) <= reach2 && disc_in_reach(d, p, v, reach)) return 1;
  }
  return 0;
}

// The rangefinders' readings (m) of the state in d's kinematics, as mj_sensorPos computes them
// (mj_ray from the site along its z axis, every geom group, static geoms, the site's body
// excluded, capped at the cutoff), with the rays that cannot meet an obstacle within ray_reach_mm
// left uncast: they read -1 ("nothing", as anything beyond the IR range reads).
static void cast_ranges(const Episodes* e, const mjModel* m, mjData* d, Clearance* clear,
                        double range_m[N_SENSORS]) {
  if (!e->cast_rays) {
    for (int k = 0; k < N_SENSORS; k++) range_m[k] = d->sensordata[e->range_adr[k]];
    return;
  }
  double reach = e->ray_reach_mm;
  int near = 1;
  if (e->cast_rays == 1) {  // the whole robot far from every obstacle: most steps end here
    const double* c = d->xpos + 3 * e->site_body;
    double x = c[0] * 1000.0, y = c[1] * 1000.0, around = reach + e->sensor_offset_mm;
    double moved = clear->valid ? sqrt((x - clear->x) * (x - clear->x) + (y - clear->y) * (y - clear->y)) : 0.0;
    if (!clear->valid || moved > NEAR_SLACK_MM) {
      find_near(e, x, y, around, clear);
      moved = 0.0;
    }
    near = clear->gap - moved <= around;
  }
  for (int k = 0; k < N_SENSORS; k++) {
    const mjtNum* pos = d->site_xpos + 3 * e->site_id[k];
    const mjtNum* mat = d->site_xmat + 9 * e->site_id[k];
    mjtNum vec[3] = {mat[2], mat[5], mat[8]};
    int cast = e->cast_rays == 2;
    if (!cast) {
      double p[3] = {pos[0] * 1000.0, pos[1] * 1000.0, pos[2] * 1000.0};
      cast = (near && near_in_reach(e, clear, p, vec, reach)) || plane_in_reach(e, p, vec, reach);
    }
    if (!cast) {
      range_m[k] = -1.0;
      continue;
    }
    int geomid;
    mjtNum r = mj_ray(m, d, pos, vec, NULL, 1, e->site_body, &geomid, NULL);
    double cutoff = e->cutoff_m[k];
    range_m[k] = (cutoff > 0 && cutoff < r) ? cutoff : r;  // mju_min(cutoff, r), as MuJoCo caps it
  }
}

// The motor command of one control step: the action's wheel speeds with the motor noise, as the
// model's actuator controls (ctrl: nu values). khepmj.controller.wheel_speeds and World.motor_ctrl
// are the numpy loop's same products.
static void motor_command(const Episodes* e, int action, const double* u, double* ctrl) {
  double wheel[2] = {e->action_wheels[action][0] * e->wheel_speed, e->action_wheels[action][1] * e->wheel_speed};
  if (e->noisy) {
    // Khepera Simulator 2.0's motor noise: one factor on the whole command, U[0.9, 1.1] for a
    // translation and, for a turn, the mean of the two U[0.95, 1.05] of its two half turns
    const double* um = u + 2 * N_SENSORS;
    int turn = e->action_wheels[action][0] != e->action_wheels[action][1];
    double factor = turn ? 0.95 + 0.05 * (um[0] + um[1]) : 0.9 + 0.2 * um[0];
    wheel[0] = wheel[0] * factor;
    wheel[1] = wheel[1] * factor;
  }
  if (e->pose_kind != 1) {  // wheels: the actuators are theirs
    ctrl[0] = wheel[0];
    ctrl[1] = wheel[1];
    return;
  }
  for (int i = 0; i < e->nu; i++) ctrl[i] = wheel[0] * e->motor_map[i][0] + wheel[1] * e->motor_map[i][1];
}

static double heading_of(const Episodes* e, const double* q) {
  if (e->pose_kind == 1) return remainder_py(q[2] + M_PI, 2 * M_PI) - M_PI;  // as World.poses wraps it
  if (e->pose_kind == 2) return remainder_py(q[3] + M_PI, 2 * M_PI) - M_PI;
  double w = q[3], qx = q[4], qy = q[5], qz = q[6];  // the free joint's (x y z w qx qy qz)
  return atan2(2.0 * (w * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

// the actuator controls for one control step from this state's readings
static void control(const Episodes* e, const double* lamps_mm, const double* range_m, const double* w,
                    uint64_t key, int step, double x, double y, const double* q, double* ctrl) {
  double u[N_CHANNELS];
  if (e->noisy) {
    for (int c = 0; c < N_CHANNELS; c++) {
      uint64_t counter = (uint64_t)step * N_CHANNELS + (uint64_t)c;
      u[c] = (double)(mix(key + (counter + 1) * GOLDEN) >> 11) * (1.0 / 9007199254740992.0);
    }
  }
  double in[N_INPUTS];
  for (int k = 0; k < N_SENSORS; k++) {  // IR counts
    double dist = range_m[k] * 1000.0;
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
    // squared, with 1 mm to spare: beyond the reach every sensor reads the dark 500 anyway
    double dx = x - lamps_mm[2 * l], dy = y - lamps_mm[2 * l + 1];
    double reach = e->light_range_mm + e->sensor_reach_mm + 1.0;
    near |= dx * dx + dy * dy < reach * reach;
  }
  if (near) {  // the heading is needed only for the light geometry
    double heading = heading_of(e, q);
    double c = cos(heading), s = sin(heading);
    for (int k = 0; k < N_SENSORS; k++) {
      double px = x + c * e->sensor_pos_mm[k][0] - s * e->sensor_pos_mm[k][1];
      double py = y + s * e->sensor_pos_mm[k][0] + c * e->sensor_pos_mm[k][1];
      double facing = heading + e->sensor_angle[k];
      double dim = 0.0;
      for (int l = 0; l < e->nlamp; l++) {
        double dx = lamps_mm[2 * l] - px, dy = lamps_mm[2 * l + 1] - py;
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
  // an output is high when its sigmoid exceeds 0.5: when z > 0, except within rounding of 0,
  // where the sigmoid itself decides (as numpy's loop does)
  int high[2];
  for (int o = 0; o < 2; o++) high[o] = fabs(z_out[o]) > 1e-9 ? z_out[o] > 0.0 : sigmoid(z_out[o]) > 0.5;
  // the paper's actions (khepmj.motion): both high forward, both low back, first high turn right,
  // second high turn left
  static const int action_of[4] = {1, 3, 2, 0};  // indexed by 2 * first + second
  motor_command(e, action_of[2 * high[0] + high[1]], u, ctrl);
}

// mjfBatchFunc: one whole episode of simulation `sim`
static void episode(const mjModel* m, mjData* d, int sim, void* arg) {
  const Episodes* e = (const Episodes*)arg;
  const double* w = e->genomes + e->genome[sim] * (N_INPUTS * N_HIDDEN + N_HIDDEN * 2);
  const double* q = d->qpos + e->base_qpos;
  // a job's own goal lamp (the first of its lamps) moves the light and the goal; else the world's
  const double* lamps = e->job_lamps_mm ? e->job_lamps_mm + (size_t)sim * e->nlamp * 2 : e->lamps_mm;
  const double* goal = e->job_lamps_mm ? lamps : e->goal_mm;
  double* path = e->path ? e->path + (size_t)sim * (e->max_steps + 1) * e->pose_nq : NULL;
  memcpy(d->qpos, e->qpos0 + (size_t)sim * e->nq, sizeof(double) * e->nq);
  mju_zero(d->qvel, m->nv);
  d->time = 0.0;
  mj_forward(m, d);
  double range_m[N_SENSORS];
  Clearance clear;
  clear.valid = 0;
  cast_ranges(e, m, d, &clear, range_m);  // the sensors at the start
  int step = 0, unstable = 0;
  for (;; step++) {
    if (path) memcpy(path + (size_t)step * e->pose_nq, q, sizeof(double) * e->pose_nq);
    double x = q[0] * 1000.0, y = q[1] * 1000.0;
    // the goal test as numpy's (hypot), only where the squared distance leaves it in doubt
    double gx = x - goal[0], gy = y - goal[1], doubt = e->goal_radius_mm + 1.0;
    int reached = gx * gx + gy * gy < doubt * doubt && hypot(gx, gy) < e->goal_radius_mm;
    if (unstable || reached || step >= e->max_steps) break;
    control(e, lamps, range_m, w, e->key[sim], step, x, y, q, d->ctrl);
    double time = d->time, x0 = q[0], y0 = q[1];
    // mj_step leaves the kinematics (and MuJoCo's sensors) of the state it started from: the
    // rays are cast there, as the lockstep loop reads the rangefinders
    for (int k = 0; k < e->substeps; k++) mj_step(m, d);
    // MuJoCo resets a simulation that blew up (time goes back, the robot jumps): the
    // lockstep loop's test (khepmj.simulator.blew_up), in the same arithmetic
    unstable = !(d->time > time) || !(fabs(q[0] - x0) <= MAX_JUMP_M) || !(fabs(q[1] - y0) <= MAX_JUMP_M);
    cast_ranges(e, m, d, &clear, range_m);
  }
  e->unstable[sim] = (int8_t)unstable;
  e->steps[sim] = step;
  e->final_xy_m[2 * sim] = q[0];
  e->final_xy_m[2 * sim + 1] = q[1];
}

// MuJoCo's profiling timers (mjData.timer) read the clock some 20 times a step when no
// mjcb_time is set: 0.6-0.7 us of a 3-7 us step. No one reads them here, so while the
// episodes run the clock is this one (the physics does not depend on it); khepmj.native asks
// for it (quiet_clock) only when no one has set a clock of their own.
mjtNum khepmj_no_time(void) { return 0; }

// Run n episodes on a batch of nthread threads; returns the number of simulations that
// failed (0 on success), or -1 when the batch could not be made (message in error).
int khepmj_episodes(const mjModel* m, int n, int nthread, Episodes* e, int quiet_clock, char* error,
                    int error_sz) {
  mjBatchConfig config;
  mjb_defaultConfig(&config);
  config.nthread = nthread;
  mjBatch* b = mjb_makeBatch(m, n, &config, error, error_sz);
  if (!b) return -1;
  mjfTime clock = mjcb_time;
  if (quiet_clock) mjcb_time = khepmj_no_time;
  int failed = mjb_apply(b, NULL, 0, episode, e, 0);
  if (quiet_clock && mjcb_time == khepmj_no_time) mjcb_time = clock;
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
