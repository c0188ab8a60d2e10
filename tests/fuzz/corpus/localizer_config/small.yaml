filter: {particles_min: 10, particles_max: 20}
aliasing: {fraction: 0.1}
likelihood: {sigma_obs: 0.1, gps_sigma: 2}
