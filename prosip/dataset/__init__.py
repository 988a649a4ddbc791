"""Dataset generation (paper Section IV-A): filtering, transformation, segmentation,
projection and features, as pure functions on trajectory tables."""
