# Settings for a sensor on a ground vehicle, merged over a sensor config (config/sensors/*.yaml)
# by the benchmark scripts for scenarios driven by a vehicle (tools/bench/README.md); on a real
# vehicle, copy these keys into your config. Every key is documented in config/sensors/README.md.
registration:
  vehicle_prior:
    # No lateral or vertical velocity at the reference point. Set `reference` to the rear axle's
    # centre and the vehicle's axes (x forward, z up) in the IMU frame, as an extrinsic is
    # written; the default is the IMU itself with its axes (the simulator's vehicles).
    enabled: true
    velocity_sigma: 0.01
# The road a vehicle ahead uncovers is returned to the registration; the prior keeps the
# along-track estimate from drifting with it (tunnel_traffic: 0.09 % of the path).
dynamic:
  surface_tolerance: 0.1
