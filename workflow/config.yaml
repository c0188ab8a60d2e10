# Configuration of the results workflow (workflow/Snakefile). Paths are relative to the
# repository root (the workflow's working directory), so the same files work on a laptop and
# on a cluster with a shared file system. Override any key on the command line, e.g.
#   snakemake -s workflow/Snakefile --cores 2 --config real_dataset=/data/rh_run1
spf: build/apps/spf            # the spf executable (scripts/build.sh)
out: out/results               # everything the workflow writes

# The real Riseholme traverse: imported once per GPS-noise seed (paper 2's gm model).
real_dataset: ../shared/data/riseholme/rh_run1
real_map: maps/riseholme/riseholme.spfmap
real_config: cfg/riseholme.yaml          # our filter, LiDAR-only semantics
real_seeds: [11, 22, 33]                 # GPS noise seeds = filter seeds
# AMCL as it would need to be to follow the real robot (method amcl-tuned, known start): the
# odometry over-rotates every U-turn by 1.208 (tools/odom_turn_ratio.py against the ground truth:
# a calibration on this traverse), so its rotation is scaled by 1 / 1.208, and the odometry
# alphas are 0.002 instead of 0.2 (of 0.2, 0.05, 0.02, 0.01, 0.005, 0.002 the most stable over
# filter seeds 1-6; docs/evaluation.md). Both are tuned on the traverse they are evaluated on.
amcl_tuned_args: "--odom-rotation-scale 0.828 --alpha1 0.002 --alpha2 0.002 --alpha3 0.002 --alpha4 0.002"
real_ablations: [no-free-space, no-hypotheses, no-across-evidence, no-reversal, no-along-copies, no-calibration, no-rotation-scale, no-translation-scale, white-gps, adaptive-alpha, no-gps, poles-only, trunks-only, no-background, walls-only, points-only]

# The lambda_h x lambda_m grid (paper Fig. 4) on the real traverse, derived from real_config.
# range_error_cap follows lambda_m (a hit never costs more than a miss), as in real_config.
lambda_values: [1, 2, 3, 4, 5]
lambda_seeds: [11]

# Simulated paper-like traverses with camera semantics, both directions; the same seed gives
# both the same world and survey, so each direction's AMCL grid is mapped from the other.
sim_scenarios: [paper, paper-reverse]
sim_seeds: [11]
sim_config: cfg/camera.yaml
sim_ablations: [no-gps, poles-only, trunks-only, no-background, adaptive-alpha, walls-and-points, points-only]

# Simulated traverses calibrated to the real one (cfg/sim/riseholme-lidar*.yaml: the Riseholme
# survey, rh_run1's route, LiDAR-only, gm GPS, the real error statistics; docs/simulator.md),
# both directions, run with the real-traverse configuration, its ablations and the baselines.
lidar_sim_scenarios: [riseholme-lidar, riseholme-lidar-reverse]
lidar_sim_seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
