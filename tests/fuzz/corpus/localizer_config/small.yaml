frontend: {type: lidar}
filter: {particles: 20, init_particles: 40}
hypotheses: {fraction: 0.1}
likelihood: {sigma_obs: 0.1, gps_sigma: 2}
