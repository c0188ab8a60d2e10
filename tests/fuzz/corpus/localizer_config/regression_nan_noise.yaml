motion: {a1: .nan}
likelihood: {gps_sigma: nan}
