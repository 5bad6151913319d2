# The paper's values (section 5) and our choices where it is silent.
# Methods 1-8 are this file plus a few switches (configs/methodN.yaml); so are 9-12, beyond the paper
# (docs/MODEL.md "Methods 9 and 10" and "The robots' optimiser").
seed: 0
generations: 100
arena: paper                 # arena/paper.xml; any arena file path works (arena/README.md)
# not in the paper (issue 16): several layouts in one run, e.g. [paper, corner, maze]; each pattern
# then picks one (--arena a --arena b on the command line). []: `arena` alone
arenas: []

world:
  model: wheeled             # not in the paper: 'planar' slides the same chassis and sensors on x, y, yaw
                             # joints instead of wheels, 2.5x cheaper to simulate; 'upright' is the
                             # wheeled robot unable to pitch or roll (docs/MODEL.md)

evaluation:
  max_steps: 2000            # "the robot stops when the number of moves reaches 2,000"
  goal_radius_mm: 50         # not in the paper: the 55 mm robot touches the lamp's 34 mm base
  noise: true                # Khepera Simulator 2.0's sensor and motor noise
  occlusion: false           # that simulator's light passes through obstacles

robots:
  # not in the paper: what breeds the robots. ga: the paper's GA (the keys down to elitism); cma: CMA-ES
  # through pycma's ask/tell (robots.cma), told the negated fitness since it minimises (docs/MODEL.md
  # "The robots' optimiser"; methods 11 and 12). Either works with any method's patterns; one's keys
  # given to the other are refused (it would ignore them).
  optimizer: ga
  population: 100
  selection_rate: 0.2        # truncation selection
  crossover_rate: 0.8        # two-point crossover
  mutation_rate: 0.002       # weight-by-weight mutation
  mutation_sigma: 1.0        # not in the paper: a mutated weight gets N(0, 1) added (the init scale)
  init_sigma: 1.0            # not in the paper: weights start N(0, 1), so sigmoids start unsaturated
  elitism: true              # not in the paper: the selected 20 % survive unchanged, so the best is never lost
  cma:                       # robots.optimizer: cma only
    sigma0: 1.0              # the initial step size: with the mean at 0, generation 0 is N(0, 1) per weight,
                             # the GA's init_sigma, so both optimisers start from one distribution
    population: null         # null: robots.population (100), so a method costs the same evaluations a
                             # generation as with the GA; pycma's own default for 323 weights would be 21
    covariance: full         # full: pycma's default, what a user gets today, and at 323 weights its update is
                             # cheap beside the simulation; diagonal: sep-CMA-ES, whose variances learn faster
    # What inter-generation fitness (coevolution.inter_generation) means for CMA-ES: its samples live one
    # generation, so none would have a record; with it on, the best `survivors` robots of a generation by
    # that fitness re-enter the next unchanged (pycma's inject) and keep their record, as the GA's elites
    # do, and CMA-ES ranks every robot by that fitness. Off: every robot is a fresh sample, none kept.
    # 3: the modified co-evolution's top_k, the robots that judge the patterns. 0 with it on is refused.
    survivors: 3

patterns:
  population: 20
  selection_rate: 0.2
  crossover_rate: 0.8
  mutation_rate: 0.5         # not in the paper: per gene (x, y, heading); a pattern has 3 genes, so only a high rate explores
  mutation_sigma_mm: 150     # a mutated x or y moves by N(0, 150 mm); a point that lands in an obstacle is repaired
  mutation_sigma_heading: 0.5
  elitism: true
  # not in the paper (issue 16): a pattern also carries the goal lamp (x, y, heading, lamp x, lamp y),
  # drawn over free space and evolved like the start (docs/MODEL.md "Any goal, any layout"); any method
  any_goal: false

coevolution:
  scheme: standard
  top_k: 3                   # modified co-evolution: the top 3 of the other population evaluate
  robot_repeats: 2           # "each environment pattern is used twice" for the robots
  fixed_start: [500, 500, 0] # method 1: the centre, facing +x
  sharing: false
  sharing_radius_mm: 250     # R = 250
  inter_generation: false
  # not in the paper: the last 5 generations; long enough to outlast one bad set of
  # patterns, short enough that an old lucky score does not keep a robot forever
  inter_generation_window: 5
  inter_generation_mode: mean
  # Methods 9-10 (not in the paper). What `sharing: true` shares among patterns: distance (the
  # paper's: divided by the patterns closer than R) or competitive (Rosin & Belew 1997: a pattern
  # earns, for each robot it defeats, 1 / the patterns that defeat that robot; ties broken by the
  # distance-shared score). A robot is defeated when it does not reach the goal.
  pattern_sharing: distance
  # The hall of fame (Rosin & Belew 1997): past patterns that defeated the best robot, faced
  # again by every robot so that what was learnt is not forgotten. 0: none (methods 1-8).
  archive_size: 0
  archive_sample: 3          # archive patterns every robot faces once per generation (its fitness: the mean per pattern)
  archive_entries: 1         # at most this many enter per generation (R&B: one champion per generation)
  archive_min_distance_mm: 100  # an entry closer than this to one already kept is not added (no duplicates)
  archive_leaves: oldest     # a full archive drops its oldest; solved: the one that defeated the fewest robots when last faced

run:
  threads: null              # all cores
  backend: local
  ray_address: null
  ray_actors: null           # Ray actors for this run (null: one per free CPU); fewer lets runs share a cluster
  grid_png: true             # the 100-start success picture at the end of a run
  grid_trials: 2
  video: false               # best.mp4 of the best controller at the end of a run (--video)
  video_starts: 4            # from that many of the 100 test starts, spread over the grid
  video_every: 4             # a frame every 4 control steps
  video_size: 480            # 480 x 480 pixels
