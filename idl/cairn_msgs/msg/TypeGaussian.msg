# The Gaussian of one primitive type over its state vector. The covariance is symmetric and sent
# as its upper triangle packed row by row: entries (i, j) with i <= j in the order (0,0) (0,1) ..
# (0,d-1) (1,1) .. (d-1,d-1), dimension * (dimension + 1) / 2 values (box 55, cylinder 36,
# sphere 10); it must be positive semi-definite. The dimension is declared and must match the
# type (box 10, cylinder 8, sphere 4).
uint8 type                  # Primitive constants
uint32 dimension
float64[] mean              # dimension values
float64[] covariance        # upper triangle row by row: dimension * (dimension + 1) / 2
int32 hypotheses            # RANSAC hypotheses of this type that were averaged
float64 effective_samples   # Kish effective sample size of their weights
# The reach Gaussian (docs/probabilistic-scene.md, the standing-scene model): both empty (none),
# or dimension values and the upper triangle like mean and covariance.
float64[] reach_mean
float64[] reach_covariance
