# The large log of the viewer's measurements (viewer/README.md): a two-hour
# M-TRAN III walker trial with gait tables, 4800 iterations of 1.5 s.
name: mtran-walker-2h
robot: ../../robots/mtran-walker.yaml
fmu: ../../build/fmus/mtran_gait_table.fmu
period: 1.5
comm_step: 0.01
iterations: 4800
poses_every: 0.1     # s: 15 samples per gait period, enough to see the gait
stop_on_fall: false  # the whole two hours, fallen or not
