# Golden renders: small and seeded. Beauty layers are Monte-Carlo estimates, but with a fixed
# seed the paper sampler reads the same random vectors, so two renders on one driver agree to
# float precision; the RMSE bound leaves room for other drivers' arithmetic.
set(GOLDEN_SIZE 64x64)
set(GOLDEN_SEED 7)
set(GOLDEN_MAX_RMSE 0.02)
