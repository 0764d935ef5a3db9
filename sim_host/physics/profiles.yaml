# The physics profiles of sim_host: named ODE world settings, compiled into
# the binary (physics/ph_profile_text.S) and read once by physics/ph_profile.c,
# which checks every field. Why each number is what it is: sim_host/README.md,
# "Physics profiles" and "USSR as it ran"; sources: ussr-models.md sections 1,
# 2 and 7.
#
# `bases` are settings profiles start from; they cannot be chosen. A profile
# (or base) with `from: N` takes every field of N (defined above it) and
# changes the ones it names; after that every field must be set. Fields:
#   robots          atron | mtran: the module type the profile is made for
#   dt              s per physics step
#   gravity         m/s^2, along -y
#   erp             world and contact error reduction
#   cfm             constraint mixing of contacts and joint stops
#   joint_cfm       world CFM: every other joint row and motor
#   solver          quickstep | exact (dWorldStep, the exact LCP)
#   iterations      quickstep iterations
#   hemispheres     hull | trimesh (ATRON hemispheres as ODE trimeshes)
#   latches         merged (latched parts one body) | fixed (ODE fixed joints)
#   surface_layer   m of allowed contact penetration
#   linear_damping  factor on every body's linear velocity after each step:
#                   1 = none, USSR's hack 0.5
#   mu_ground       module-ground Coulomb friction per module type
#   mu_module       module-module friction
#   max_contacts    per colliding geom pair (1..64)
#   contact_spread  true: keep max_contacts of the pair's contacts spread over
#                   the patch; false: ODE's first max_contacts
#   space           hash | sap | simple: ODE's broad phase; spheres: bounding
#                   spheres sorted along z (physics/ph_broad.c; hull hemispheres)
#   explode_speed   m/s (and 10x rad/s) counted as exploded
# USSR's quirks, each a switch (sim_host/README.md, "USSR as it ran"):
#   guard_torque    overshoot guard per module type: when a hinge turns faster
#                   than commanded or the wrong way, zero speed at this torque
#                   (N m; 0 = off). USSR: 15 ATRON (JMEATRONFactory.java:153),
#                   8 M-TRAN (its stop torque defaults to the motor's)
#   bang_bang       limited joints' set-points: full speed toward the target
#                   every step, no dead band
#   box_inertia     ATRON parts with USSR's (odejava's) inertia
#   mtran_masses    M-TRAN parts with USSR's masses and inertias
# USSR asked for 50 contacts per pair (OdePhysicsSpace.java:344); the
# defaults keep 8 (measured: sim_host/README.md, "Contacts per pair").

bases:
  no-quirks:
    guard_torque: {atron: 0, atron-limited: 0, mtran: 0}
    bang_bang: false
    box_inertia: false
    mtran_masses: false
    hemispheres: hull
    latches: merged
    contact_spread: false
    max_contacts: 8
    space: hash
  # What every ussr ATRON profile shares (dt, quickstep 15, damping 0.5).
  atron-ussr:
    from: no-quirks
    robots: atron
    dt: 0.01
    gravity: 9.82
    erp: 0.8
    cfm: 1e-4
    joint_cfm: 1e-4
    solver: quickstep
    iterations: 15
    surface_layer: 0.001
    linear_damping: 0.5
    mu_ground: {atron: 1.0, atron-limited: 1.0, mtran: 100.0}
    mu_module: 0.002
    explode_speed: 20.0
  # What every ussr M-TRAN profile shares (dt 0.005, damping 0.5). M-TRAN's
  # light link between two motorised hinges makes quickstep's 15 SOR
  # iterations diverge from the constraints (a held joint yields 10 deg,
  # stops are passed), so without USSR's masses the exact solver runs. The
  # walker's ring is a closed loop of hinges whose set-points can disagree:
  # joint CFM 1e-3 softens it, so its LCP degenerates less often
  # (sim_host/README.md, "Closed loops").
  mtran-ussr:
    from: atron-ussr
    robots: mtran
    dt: 0.005
    joint_cfm: 1e-3
    solver: exact
  atron-quirks:
    from: atron-ussr
    guard_torque: {atron: 15, atron-limited: 15, mtran: 8}
    bang_bang: true
    box_inertia: true

profiles:
  # The ATRON profile before the USSR quirks, with a sweep-and-prune broad
  # phase: the same contacts as the hash space of ussr-legacy, found faster
  # (sim_host/README.md, "Speed").
  ussr: {from: atron-ussr, space: sap}
  # ussr as it was before the speed work (hash space): the sweeps' speed
  # reference runs it.
  ussr-legacy: {from: atron-ussr}
  # ussr with 4 contacts per pair spread over the patch: 1.3x faster, but
  # robots at rest creep 3-5x more, so not the default ("Speed").
  ussr-contacts4: {from: ussr, max_contacts: 4, contact_spread: true}
  # USSR's latches as fixed joints (for comparison; they drift).
  ussr-fixed: {from: atron-ussr, latches: fixed}
  # Trimesh hemispheres, to measure the hull-vs-trimesh choice.
  ussr-trimesh: {from: atron-ussr, hemispheres: trimesh}
  # One USSR quirk each, to measure it alone.
  ussr+inertia: {from: atron-ussr, box_inertia: true}
  ussr+guard: {from: atron-ussr, guard_torque: {atron: 15, atron-limited: 15, mtran: 8}}
  ussr+bangbang: {from: atron-ussr, bang_bang: true}
  ussr+contacts50: {from: atron-ussr, max_contacts: 50}
  # The ATRON default: the quirks with a measured effect, 8 contacts, and the
  # bounding-sphere broad phase: the contacts of ODE's hash space, found
  # 1.25x faster ("Speed").
  ussr-asran: {from: atron-quirks, space: spheres}
  # ussr-asran with ODE's hash space, as the ATRON experiments in results/
  # ran before the sphere broad phase: the same contacts in another order.
  ussr-asran-hash: {from: atron-quirks}
  ussr-asran+contacts50: {from: atron-quirks, max_contacts: 50}
  ussr-asran-fixed: {from: atron-quirks, latches: fixed}
  ussr-mtran: {from: mtran-ussr}
  # Without USSR's velocity-halving damping, to measure what the hack does
  # to the M-TRAN robots (results/DISCUSSION.md, falls).
  ussr-mtran-undamped: {from: mtran-ussr, linear_damping: 1.0}
  ussr-mtran+guard: {from: mtran-ussr, guard_torque: {atron: 15, atron-limited: 15, mtran: 8}}
  ussr-mtran+bangbang: {from: mtran-ussr, bang_bang: true}
  ussr-mtran+contacts50: {from: mtran-ussr, max_contacts: 50}
  ussr-mtran+masses: {from: mtran-ussr, mtran_masses: true}
  ussr-mtran+quickstep: {from: mtran-ussr, solver: quickstep}
  ussr-mtran+masses+quickstep: {from: mtran-ussr, mtran_masses: true, solver: quickstep}
  # The M-TRAN default: every quirk but the 50 contacts, and USSR's joint
  # CFM 1e-4: quickstep holds the poses with USSR's masses.
  ussr-mtran-asran:
    from: mtran-ussr
    joint_cfm: 1e-4
    solver: quickstep
    guard_torque: {atron: 15, atron-limited: 15, mtran: 8}
    bang_bang: true
    mtran_masses: true
  ussr-mtran-asran+contacts50: {from: ussr-mtran-asran, max_contacts: 50}
  # ussr-mtran-asran with the bounding-sphere broad phase: the same contacts,
  # 1.2-1.3x faster on the walker. Not the default: the Fig. 6 trials stay
  # reproducible to the byte, and the M-TRAN rest test's margin lies inside
  # the noise of the contacts' order ("Speed").
  ussr-mtran-asran+spheres: {from: ussr-mtran-asran, space: spheres}
  # Physically plausible: no damping hack, real inertias and masses,
  # P-law set-points, no guard, module-module friction 0.5.
  realistic:
    from: atron-ussr
    dt: 0.005
    iterations: 30
    linear_damping: 1.0
    mu_ground: {atron: 1.0, atron-limited: 1.0, mtran: 1.0}
    mu_module: 0.5
  realistic-mtran:
    from: realistic
    robots: mtran
    joint_cfm: 1e-3
    solver: exact

# The profiles a robot runs unless told otherwise: the paper's experiments.
defaults: {atron: ussr-asran, atron-limited: ussr-asran, mtran: ussr-mtran-asran}
