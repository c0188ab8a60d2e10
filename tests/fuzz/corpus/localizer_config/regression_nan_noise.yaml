frontend: {type: lidar}
motion: {translation_sigma_per_m: .nan}
