# Traction on wet rail (issue 14, docs/creep.md "Traction and braking"): the paper's suspended
# bogie with Polach's creep law and his wet-rail parameter set (Polach 2005, Table 2: the friction
# falls with the slip velocity), y0 = 5 mm, and a tractive torque on each axle raised from 0 to
# 24 kN m in 5 s, then held. Each wheelset's spin is solved from its pitch balance; the CSV's
# Tx/N columns give the adhesion each wheel uses (about 0.18 once the torque is held, against the
# wet rail's peak of about 0.22 at 100 km/h). Raise the torque to 30 kN m and the run stops with
# the status adhesion_limit: the wheelset would spin up.
# `bogiesim run scenarios/traction_wet_rail.yaml`
scenario: traction_wet_rail
description: "Suspended bogie on wet rail (Polach), tractive torque 0 -> 24 kN m per axle in 5 s"
parameter set: paper_locomotive_bogie
model: exudyn_2dof
suspension: suspended
creep law: polach
creep law settings:
  parameter set: wet          # Polach 2005, Table 2 (brings mu0 = 0.3)
speeds [km/h]: [50, 100, 150]
end time [s]: 20.0
traction:
  torque [N m]: [24000, 24000]   # front, rear wheelset; positive: traction, negative: braking
  time [s]: [0, 5]
  torque factor [-]: [0, 1]      # linear from 0 to 1 in 5 s, then held
initial values:
  y [m]: 0.005
  psi [rad]: 0.0
  dy [m/s]: 0.0
  dpsi [rad/s]: 0.0
integrator:
  step size [s]: 0.0025       # the first step tried: halved until the accuracy holds
  accuracy [% of y0]: 0.1     # error bound of y(t) by step doubling (docs/performance.md)
  spectral radius [-]: 0.9
  relative tolerance [-]: 1.0e-8
  absolute tolerance [-]: 1.0e-10
outputs:
  sample period [s]: 0.01
  figures: true
