# Golden renders: small and seeded. References are statistical (after Mitsuba 3's render
# tests): `strata reference` renders GOLDEN_ESTIMATES independent estimates at the graph's own
# sample counts and stores their mean and per-pixel variance; the test renders one more
# estimate with a seed of its own and z-tests it pixel by pixel (`strata compare --variance`).
# Deterministic layers (depth, normals) have zero variance and must match to half precision.
set(GOLDEN_SIZE 64x64)
set(GOLDEN_SEED 7)
set(GOLDEN_REFERENCE_SEED 1000)
set(GOLDEN_ESTIMATES 32)
set(GOLDEN_Z 5)
set(GOLDEN_MAX_OUTLIERS 0.02)
