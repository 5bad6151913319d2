method: 5
seed: 3
generations: 100
arena: arena/ks-lamp.xml
arenas: []
world:
  model: wheeled
evaluation:
  max_steps: 2000
  goal_radius_mm: 50.0
  noise: true
  occlusion: false
robots:
  population: 100
  selection_rate: 0.2
  crossover_rate: 0.8
  mutation_rate: 0.002
  mutation_sigma: 1.0
  init_sigma: 1.0
  elitism: true
patterns:
  population: 20
  selection_rate: 0.2
  crossover_rate: 0.8
  mutation_rate: 0.5
  mutation_sigma_mm: 150.0
  mutation_sigma_heading: 0.5
  elitism: true
  any_goal: false
coevolution:
  scheme: standard
  top_k: 3
  robot_repeats: 2
  fixed_start:
  - 170.0
  - 220.0
  - 0.0
  sharing: true
  sharing_radius_mm: 250.0
  inter_generation: true
  inter_generation_window: 5
  inter_generation_mode: mean
  pattern_sharing: distance
  archive_size: 0
  archive_sample: 3
  archive_entries: 1
  archive_min_distance_mm: 100.0
  archive_leaves: oldest
run:
  threads: null
  backend: local
  ray_address: null
  ray_actors: null
  grid_png: true
  grid_trials: 2
  video: false
  video_starts: 4
  video_every: 4
  video_size: 480
