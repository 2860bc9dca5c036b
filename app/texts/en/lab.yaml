# The lab's texts (English). key: text; {fields} the same as in Portuguese.
folder_lesson: Lesson
lesson_choose: Lesson
lesson_none: — none —
lesson_intro: 'Pick a lesson: its text appears here and the lab gets ready for it.'
lesson_slides: 'Follows slides {first}–{last} (syllabus section {section}) · robot: {robot}'
lesson_open_lab: Set the lab up for this lesson
lesson_symbolic: The model of {robot} derived symbolically (sympy, by Lagrange's equations)
lesson_steps: Guided steps
lesson_step: 'Step {k}: set up'
lesson_progress: 'Steps done: {done} of {total}'
lesson_exercises: Exercises
lesson_student: Your identifier (e.g. student number)
lesson_student_hint: 'The exercises'' numbers depend on it: classmates get different numbers, and yours
  are always the same.'
lesson_need_student: Type your identifier above to get your numbers.
lesson_answer: Answer {k} [{unit}]
lesson_answer_hint: A number (0.5), a vector [a, b] or a matrix a b; c d.
lesson_check: Check {k}
lesson_show_solution: Show solution {k}
lesson_right: ✓ Correct (tolerance {tol}).
lesson_wrong: '✗ Not yet. Hint: {hint}'
lesson_unreadable: 'Could not read the answer: {reason}'
lesson_solution: 'Solution: {solution} (answer: {answer} {unit})'
lesson_setup_done: 'Lab set up: {what}'
lesson_broken: 'Some lessons could not be loaded (the file and field are named):'
lab_title: Dinâmica Lab
intro: 'Move the joints, edit the inertias and watch M(θ), C(θ, θ̇), G(θ) and Ṁ − 2C live. This tab is
  yours alone: nothing you change shows in your classmates'' tabs.'
language: Language
robot: Robot
robot_hint: Switching robot starts again at the home pose, without the inertia edits.
folder_view: Scene
show_frames: Link frames
show_ee: End-effector inertia ellipsoid (M̄)
show_ee_hint: 'Operational space (lesson 15): semi-axes ∝ √(effective mass) along the directions of Λ_v⁻¹
  = J_v M⁻¹ J_vᵀ, at the end-effector origin.'
ee_masses: 'Effective masses at the end effector: {masses} kg · κ(J) = {cond}'
ee_singular: '⚠ Near a singularity: κ(J) = {cond}; M̄ grows without bound in one direction.'
ee_unavailable: 'Only for non-redundant arms (planar, or with 6 joints): {reason}'
show_frames_hint: Frame i of each link, on joint i's axis (x red, y green, z blue).
show_inertia: CoM and inertia ellipsoids
show_inertia_hint: 'Sphere: centre of mass C_i. Ellipsoid: the uniform solid with the same mass and principal
  moments, along the principal axes.'
view_planar: 'Planar arm: the camera looks perpendicular to the plane of motion.'
view_spatial: 'Spatial arm: drag to orbit the camera freely.'
model_warnings: Model warnings
folder_joints: Joints
theta_label: θ{i} {joint} [{unit}]
theta_hint: Position of joint {joint}, between {lower} and {upper} {unit}.
theta_dot_label: θ̇{i} {joint} [{unit}/s]
theta_dot_hint: 'Velocity of joint {joint}: it enters C(θ, θ̇), Ṁ and N.'
home: Home pose
pose: Pose “{name}”
zero_velocity: Zero θ̇
folder_matrices: Live matrices
c_form: Form of C
c_form_hint: Both forms give the same C θ̇; only with Christoffel is N = Ṁ − 2C skew-symmetric.
form_slides: 'slides: M_D − ½ M_Dᵀ'
form_christoffel: Christoffel
state_line: At the state θ = {q}, θ̇ = {qd} (SI units).
M_title: Mass matrix M(θ)
M_units: 'M_ij in {units}; colour: red > 0, blue < 0, strength ∝ |M_ij| / max |M|.'
eigenvalues: Eigenvalues of M
condition: Condition number κ(M) = λ_max / λ_min
C_title: Coriolis and centrifugal matrix C(θ, θ̇)
C_units: 'C_ij in {units} (form: {form}); C θ̇ in {torque}.'
G_title: Gravity vector G(θ)
G_units: G_i in {torque}.
N_title: N = Ṁ − 2C
N_units: N_ij in {units}. ‖N + Nᵀ‖ = {skew} (zero when N is skew-symmetric); θ̇ᵀ N θ̇ = {power} W (always
  zero).
units_M_revolute: kg·m²
units_M_mixed: kg·m² (revolute–revolute), kg·m (revolute–prismatic), kg (prismatic–prismatic)
units_C_revolute: kg·m²/s = N·m·s
units_C_mixed: the units of M per second
units_torque_revolute: N·m
units_torque_mixed: N·m (revolute joints) or N (prismatic)
singular: M singular
folder_inertia: Inertia editor
link: Link
mass: Mass m [kg]
com: r_c [m]
com_hint: 'Centre of mass: from O_i to C_i, in the axes of frame i.'
shape: I_c from
shape_hint: Uniform solids about C_i, edges/axis along the axes of frame i.
shape_keep: keep the current tensor
shape_box: box l × w × h
shape_cylinder: cylinder r × h (z axis)
shape_sphere: sphere of radius r
shape_rod: thin rod of length l (z axis)
shape_tensor: typed tensor
rod_length: Length l [m]
shape_rpy: Orientation (roll, pitch, yaw) [°]
shape_rpy_hint: 'The solid''s axes relative to frame i''s: R = Rz(yaw) Ry(pitch) Rx(roll); I_c = R I_solid
  Rᵀ. The solid is drawn, translucent, centred at C_i.'
box_size: l × w × h [m]
box_size_hint: Edges along x, y, z of frame i.
radius: Radius r [m]
height: Height h [m]
tensor_diag: Ixx, Iyy, Izz [kg·m²]
tensor_products: Ixy, Ixz, Iyz [kg·m²]
tensor_hint: I_c about C_i, axes of frame i (products with URDF's sign).
apply: Apply
reset_link: Reset this link
reset_all: Reset all links
edit_ok: 'Link {link} updated: M, C, G, N and the scene now use the new values (this tab only).'
reset_link_ok: Link {link} reset to the robot file's values.
reset_all_ok: All links reset to the robot file's values.
refused: '**Refused** — the previous value is kept. Reason (from the dynamics engine): {reason}'
info_title: Link {link} now
info_mass: m = {mass} kg
info_com: r_c = {com} m (from O_i to C_i, axes of frame i)
info_Ic: I_c about C_i, axes of frame i [kg·m²]
info_Ii: 'I^i about O_i, axes of frame i [kg·m²]: I^i = I_c + m(‖r_c‖² 𝓘 − r_c r_cᵀ)'
info_principal: 'Principal moments of I_c: {moments} kg·m²; principal axes (columns, axes of frame i):'
info_triangle: 'Note: these moments violate the triangle inequality (I1 + I2 < I3): no real body has them.'
folder_sim: Simulation
play: ▶ Play
pause: ‖ Pause
step: ▶| One step Δt
reset_sim: ⟲ Reset
sim_help: 'While the simulation runs, the sliders follow θ. Dragging a slider **holds** that joint: θᵢ
  jumps to the slider, θ̇ᵢ = 0, and the simulation goes on from there; a typed θ̇ gives a push. Controller,
  physics and inertias apply at once. “Reset” returns to the pose the simulation started from (t = 0);
  changing the pose while paused starts a new run.'
sim_running: ▶ running · t = {t} s
sim_paused: ‖ paused · t = {t} s
lab_waiting: 'Preparing your lab… (the class is arriving: number {position} in line)'
sim_slow: '⏱ real time ×{factor} — a smaller step than the lab can keep up with: Δt = {dt} s asks for
  more work than your share of the engine allows, so your simulation runs slower than the clock (only
  yours). Increase Δt or lower the time scale.'
sim_stopped: ‖ stopped · press Play or One step
beyond_limits: '⚠ {joints} beyond the joint limits: the slider shows the limit; the simulation does not
  enforce limits (the course''s equations have no joint stops).'
sim_message: '**Simulation paused** — {message}'
time_scale: Time scale
time_scale_hint: Simulated seconds per wall-clock second (1 = real time).
integrator: Integrator
integrator_semi_implicit_euler: semi-implicit Euler (1st order, symplectic)
integrator_rk4: Runge–Kutta 4 (4th order)
dt: Step Δt [s]
dt_hint: Integration step, from 0.0001 to 0.05 s.
fd_method: Forward dynamics θ̈ =
fd_aba: ABA (articulated bodies, O(n))
fd_mass_matrix: M⁻¹(τ − Cθ̇ − Fθ̇ − G) (mass matrix)
controller: Controller
controller_none: 'none: τ = 0'
controller_damping: 'damping: τ = −K_d θ̇'
controller_pd_gravity: 'PD + gravity: τ = K_p e − K_d θ̇ + Ĝ(θ)'
controller_computed_torque: 'computed torque: track a sinusoid'
controller_manual: manual torque (sliders)
controller_hint: e = θ_d − θ. Ĝ and the computed torque's model are the controller's (see the model error).
K_d_damping: K_d [N·m·s/rad]
K_p_pd: K_p [N·m/rad]
K_d_pd: K_d [N·m·s/rad]
K_p_ct: K_p [1/s²]
K_d_ct: K_d [1/s]
gains_ct_hint: 'τ = M̂(θ)(θ̈_d + K_d ė + K_p e) + Ĉθ̇ + F̂θ̇ + Ĝ: with the right model, ë + K_d ė + K_p
  e = 0.'
setpoint: Set point θ_d
setpoint_start: the start pose (the sliders when Play was pressed)
setpoint_home: the robot's home pose
amplitude: Amplitude A [rad or m]
frequency: Frequency f [Hz]
trajectory_hint: θ_d(t) = θ_start + A sin(2π f t), on every joint.
per_joint: A and f per joint
amplitude_i: A{i} {joint} [{unit}]
frequency_i: f{i} {joint} [Hz]
model_error: 'Model error: mass of the last link [%]'
model_error_hint: The controller uses m̂ = m (1 + x/100) for link {link}; the simulated robot does not
  change.
tau_i: τ{i} {joint} [{unit}]
folder_physics: Physics
gravity: Gravity g
friction: Viscous friction F θ̇ (the robot's)
rotor: Rotor inertia I_m N² (the robot's)
physics_hint: 'Off: g = 0, F = 0 or I_m = 0 for this arm (panels and simulation).'
force_on: End-effector force f_ext
force: f_ext [N] (world axes)
force_hint: 'The force the end effector exerts on its environment (the arrow): τ = Mθ̈ + Cθ̇ + Fθ̇ + G
  + Jᵀf_ext; the environment pushes the arm with −f_ext.'
split_title: Torque split
split_tau: τ (controller)
split_ext: −Jᵀf_ext
split_Mqdd: M θ̈
split_Cqd: C θ̇
split_G: G
split_Fqd: F θ̇
split_note: 'In {torque}: τ − Jᵀf_ext = Mθ̈ + Cθ̇ + G + Fθ̇, θ̈ by the ABA (residual {residual}).'
split_waiting: The torque split shows at the simulation's next update.
folder_plots: Live plots
plots_intro: 'x axis: simulated time t [s], a window of the last {window} s.'
plot_theta: Positions θ(t)
plot_energy: Energy [J]
plot_power: Power [W]
plot_passivity: Passivity of N = Ṁ − 2C [W]
series_theta: θ{i}
series_theta_ref: θd{i}
series_K: K (kinetic)
series_P: P (potential)
series_E: E = K + P
series_power: θ̇ᵀτ injected
series_power_friction: θ̇ᵀτ − θ̇ᵀFθ̇
series_dEdt: dE/dt (finite difference)
series_qdNqd: θ̇ᵀNθ̇
series_xNx: xᵀNx (x fixed, random)
drift: 'Drift of E: E(t) − E({t0} s) = {drift} J; max |ΔE| = {max} J.'
drift_none: 'Drift of E: —'
energy_note: With τ = 0 and no friction E must stay flat (its drift is the integrator's error); with τ
  = −K_d θ̇ it can only decrease. The drift counts from your last change.
power_note: dE/dt between two updates must equal θ̇ᵀτ − θ̇ᵀFθ̇ (with f_ext, τ includes −Jᵀf_ext).
passivity_note: 'C in the form {form}: θ̇ᵀNθ̇ = 0 always; xᵀNx = 0 for every x only with Christoffel.'
plot_tracking: Tracking error θd − θ per joint [rad, m]
series_tracking: e{i} = θd{i} − θ{i}
tracking_note: Only with a controller that follows a reference (PD + gravity, computed torque). With the
  right model computed torque gives θ̈ = v and the error stays at the integrator's level; with a model
  error, it does not.
plot_constraint: Constraint wrench f_T (arm on the load) [N, N·m]
series_fT_x: f_Tx [N]
series_fT_y: f_Ty [N]
series_tau_T: τ_T [N·m]
constraint_note: 'f_T from the systems of slides 72–73 (f_T = −λ, λ the carriage''s wrench on the arm).
  Load in the arm: Aᵀf_T = 0, f_Tx = 0; separate load: f_Tx = m_c ẍ_T.'
plot_phi: Constraint drift max |φ| [m, rad] (log scale)
series_phi: max |φ|
phi_note: φ = (x_T − x_c, y_T, θ_T). With no correction the integrator lets φ grow; Baumgarte (α = β =
  10 s⁻¹) pulls φ back, the projection puts it at 0 at the end of every update (1/30 s).
drift_correction: Constraint drift correction
drift_correction_hint: How the simulation keeps φ(θ) = 0 (closed chain, lesson 16).
drift_correction_both: Baumgarte + projection
drift_correction_baumgarte: Baumgarte (α = β = 10 s⁻¹)
drift_correction_projection: Projection onto φ = 0
drift_correction_none: None
load: Load (carriage) in f_T
load_hint: Only changes how f_T is counted (slides 72–73); the motion is the same.
load_separate: Separate body m_c
load_arm: Part of the arm
folder_recursion: Recursion
rnea_folder: Recursive Newton–Euler, step by step
rnea_intro: 'Freezes the current state (θ, θ̇ and θ̈ = ABA with the simulation''s τ, 0 with no controller)
  and walks the forward sweep (link 1 … n: V_i, α_i) and the backward sweep (link n … 1: f_i, τ_i). Arrows
  at the point O_i — forward: v blue, ω purple, v̇ green, ω̇ orange; backward: F red, T brown — each scaled
  against the largest of its kind along the chain.'
rnea_prev: ◀ Previous step
rnea_next: Next step ▶
rnea_restart: Restart at the current state
rnea_waiting: Click “Next step ▶” to start at the current state.
rnea_where_forward: '**Forward sweep, link {i} of {n}** (step {k} of {total})'
rnea_where_backward: '**Backward sweep, link {i} of {n}** (step {k} of {total})'
rnea_state: 'Frozen state: θ = {q}, θ̇ = {qd}, θ̈ = {qdd}'
rnea_axes: World axes, at the point O_i (origin of link i's frame); f_i is the wrench link i − 1 applies
  on link i through joint i.
rnea_forward: Forward (i = 1 … n)
rnea_backward: Backward (i = n … 1), f_{n+1} = f_ext
rnea_gravity_note: 'Gravity: α₀ = [−g; 0] (the base accelerating upwards); the slides write [g; 0], with
  the wrong sign.'
analysis_live: Update the panels below while simulating (once a second)
analysis_live_hint: At rest they always follow the state; while running, only with this option (they cost
  server CPU).
closed_folder: Closed chain (rail)
closed_intro: 'φ: how far the loop is open; φ̇ = Aθ̇; λ: the carriage''s wrench on the arm (tree, [[M,
  Aᵀ], [A, 0]]); f_T: the arm''s wrench on the load by the systems of slides 72–73 (with a separate load
  f_T = −λ).'
closed_head: <tr><th>constraint</th><th>φ</th><th>φ̇</th><th></th><th>λ</th><th>f_T</th></tr>
closed_settings: 'Correction: {correction}; load: {load} (Physics folder).'
ee_not_square: 'Ellipsoid unavailable: the end-effector task has {m} coordinates and the robot {n} joints;
  J must be square (a non-redundant arm: planar 3R or 6 joints).'
uses_folder: Uses of the recursion (slide 61)
uses_intro: 'Newton–Euler with slide 61''s inputs, beside the direct computation, at the current state:
  G with θ̇ = θ̈ = 0; Jᵀv with f_ext = v and α₀ = θ̇ = θ̈ = 0; J q and J̇ q from the forward sweep with
  θ̇ = q (here q = the arm''s current θ̇) and α₀ = θ̈ = 0.'
uses_bad_wrench: the wrench v needs finite numbers (N, N·m)
uses_force: 'v: force F [N]'
uses_moment: 'v: moment T [N·m]'
uses_head: <tr><th></th><th>by the recursion</th><th>direct</th><th>max |diff.|</th></tr>
uses_G: G(θ) (Lagrange)
uses_JT_v: Jᵀv (geometric J)
uses_J_x: J θ̇ = [v; ω]
uses_Jdot_x: J̇ θ̇ = [v̇; ω̇]
uses_units: G, Jᵀv in N·m (N for prismatic joints); J θ̇ in m/s and rad/s; J̇ θ̇ in m/s² and rad/s²; world
  axes, at the end-effector origin.
folder_cost: Cost
cost_intro: 'Lessons 11 and 14: operations counted by an instrumented run (random revolute serial chains)
  and measured time per engine call.'
cost_button: Count operations n = 1…12
cost_hint: Takes about 1 s; runs in the background.
cost_idle: Press the button to count.
cost_running: Counting… {percent} %
cost_done: 'Done: n = 1…12 in {seconds} s.'
cost_failed: 'The count failed: {reason}'
plot_mul: Multiplications per call × n
plot_time: Time per call [µs] × n
series_rnea_mul: Recursive NE (counted)
series_lagrange_mul: Lagrange (counted)
series_slide_ne: 'slide 56: 150n − 48'
series_slide_lagrange: 'slide 56: Lagrangian 66,271 (n = 6)'
series_t_rnea: RNEA τ [µs]
series_t_lagrange: Lagrange M, C, G [µs]
series_t_aba: ABA θ̈ [µs]
series_t_mm: M⁻¹(τ − …) θ̈ [µs]
cost_table_title: 'n = 6: counted here × slide 56'
cost_col_here: here
cost_col_slide: slide 56
cost_row_rnea_mul: Recursive NE, mul.
cost_row_rnea_add: Recursive NE, add.
cost_row_lagrange_mul: Lagrange, mul.
cost_row_lagrange_add: Lagrange, add.
cost_fit_linear: '{what}: constant first differences ⇒ exactly {a}n {sign} {b}'
cost_fit_quartic: '{what}: constant fourth differences = {d} ⇒ leading term {lead} n⁴'
cost_fit_none: '{what}: the differences are not constant (no exact polynomial of degree ≤ 4)'
what_rnea_mul: Recursive NE, multiplications
what_rnea_add: Recursive NE, additions
what_lagrange_mul: Lagrange, multiplications
what_lagrange_add: Lagrange, additions
cost_time_n6: 'Measured time at n = 6 (best of 5): RNEA {rnea} µs, Lagrange {lagrange} µs, ABA {aba} µs,
  M⁻¹ {mm} µs.'
cost_note: 'The counts differ from the slide (general robots, kinematics included, base-origin form),
  but the shape is the same: linear against n⁴.'
folder_aba: ABA
aba_intro: 'Lesson 14: articulated bodies, slides'' form (world axes, point O_i), f_i = P_i α_i + β_i.'
aba_link: Link shown
aba_D: D_i = H_iᵀ P_i H_i of every link [{unit}]
aba_P: P_{i} of link {link} (6×6, linear first) [kg | kg·m; kg·m | kg·m²]
aba_beta: β_{i} of link {link} = [force; moment about O_i] [N; N·m]
aba_qdd: 'θ̈ [{unit}]: row 1 by the ABA (O(n)), row 2 by M⁻¹(τ − Cθ̇ − Fθ̇ − G)'
aba_diff: max |difference| = {diff} {unit}
unavailable: 'Not available at this state: {reason}'
analysis_internal_error: Internal error (logged on the server).
no_state: No state yet.
folder_spatial: Spatial operators
spatial_intro: 'Lesson 12: the recursions written as stacked matrices (slides 57–60). Row 1: from the
  operators; row 2: the engine''s direct value.'
id_M: H*Φ*MΦH = M(θ) [{unit}]
id_Cqd: H*Φ*(MΦa + b) = Cθ̇ [{unit}]
id_G: H*Φ*MΦEα₀ = G [{unit}]
id_JT: H*Φ*B = Jᵀ [m in the linear columns, 1 in the angular ones]
id_left: from the operators
id_right: direct
id_diff: max |difference| = {diff}
spatial_big: 'Φ and M are {rows} × {rows} (6n × 6n), H is {rows} × {n}, E and B are {rows} × 6: too big
  to show for n = {n} > 3; only the identities.'
spatial_phi: Φ ({rows} × {rows}, dimensionless and m)
spatial_H: H ({rows} × {n}, dimensionless)
spatial_Mbig: M ({rows} × {rows}, kg, kg·m, kg·m²)
folder_ops: Operational space
ops_intro: 'Lesson 15: M̄ẍ + C̄ẋ + F̄ẋ + Ḡ = f, f = J⁻ᵀτ (slides 66–68); task {task}.'
task_full: full [position; orientation] (linear rows in m, angular rows in rad)
task_planar: planar (x₁, x₂ in m; angle in rad)
ops_unavailable: 'Operational space not available for this robot/state: {reason}'
ops_Mbar: M̄ = J⁻ᵀ M J⁻¹ [kg in the linear rows, kg·m² in the angular ones, kg·m across]
ops_Cbar: C̄ẋ [N; N·m]
ops_Fbar: F̄ẋ (viscous friction) [N; N·m]
ops_Gbar: Ḡ = J⁻ᵀG [N; N·m]
ops_f: f = J⁻ᵀτ [N; N·m]
ops_cond: κ(J) = {cond} (dimensionless; depends on the length unit)
ops_singular: '⚠ Near a singularity: κ(J) = {cond} > {limit}. M̄ grows without bound in one direction
  and J⁻ᵀτ amplifies errors.'
push_force: 'Push: force F on the end effector [N]'
push_moment: 'Push: moment T on the end effector [N·m]'
push_planar: Push f = (F₁ [N], F₂ [N], T [N·m])
push_hint: 'In task coordinates. Arm at rest, gravity compensated: τ = G + Jᵀf.'
push_title: Push experiment (θ̇ = 0, τ = G + Jᵀf, f = {f})
push_rows: 'ẍ [m/s²; rad/s²]: row 1 M̄⁻¹f (task), row 2 J θ̈ with θ̈ from forward dynamics'
push_diff: max |difference| = {diff} m/s² (or rad/s²)
push_bad: The push needs finite numbers.
unit_M_revolute: kg·m²
unit_M_mixed: kg·m² (rev.), kg·m (mixed), kg (prism.)
unit_tau_revolute: N·m
unit_tau_mixed: N·m (rev.) / N (prism.)
unit_qdd_revolute: rad/s²
unit_qdd_mixed: rad/s² (rev.) / m/s² (prism.)
status_ready: 'Ready: {title}.'
error: '**Error** — nothing was changed. Reason: {reason}'
internal_error: '**Internal error** — nothing was changed and the session goes on; details in the server''s
  terminal.'
lesson_not_finite: The answer needs finite numbers (nan, inf or a number too large, such as 1e999, do
  not count).
# ---- joining a class (app/lab/views/account.py)
folder_class: Class
class_guest: 'You are a **guest**: nothing you do here is kept. Join a class to keep your work and come
  back to it on any device.'
class_no_store: 'This server keeps no work: everything you do here is lost when the tab closes.'
class_code: Class code
class_code_hint: The 6 letters and digits your teacher gave (no 0, O, 1 or I).
class_name: Your name
class_number: Student number
class_number_hint: 'Your student number (letters, digits, dot, dash): unique in the class.'
class_join: Join the class
class_resume_code: Resume code
class_resume_hint: The code the lab gave you when you joined the class (XXXX-XXXX-XXXX).
class_resume: Back to my work
class_working: One moment…
class_joined: '**{name}** ({number}), class **{code}**: your work is kept.'
class_resume_note: 'Your resume code: **`{resume}`** — write it down: with it you come back to your work
  on any device. Nobody else sees it.'
class_saved: ✓ Work saved.
class_not_saved: '⚠ **Not saved** ({reason}): the lab goes on and saves as soon as it can.'
class_refused: '**Could not** — {reason}'
class_restored: 'Your work is back: {robot}, {attempts} exercise attempts.'
lesson_identity: 'Your exercises'' numbers come from your place in the class: **{name}** ({number}).'
class_link: 'For this browser to come back to your work by itself when the page reloads, open [your personal
  link]({link}) (and bookmark it). On a shared computer, when you finish: [leave this browser]({leave}).'
# the teacher's room (issue 14): the solution gate, lessons open / closed, the banner, watching
lesson_solution_wait: 'One moment… (checking whether the solution may be shown yet)'
lesson_solution_after_wrong: 'The solution appears after {need} wrong attempts (you have {wrong}).'
lesson_solution_after_deadline: 'The solution appears after the deadline of this lesson ({deadline}).'
lesson_solution_no_deadline: 'no deadline set yet'
lesson_solution_never: 'The solution of this exercise has not been released by your teacher.'
lesson_solution_unsaved: 'Your last attempt is still being saved: try again in a moment.'
lesson_solution_join: 'That identifier is a class student''s: join the class (Class folder) to see your solutions.'
lesson_closed: 'Lesson {lesson} is closed by the teacher: it cannot be opened yet.'
lesson_closed_mark: '(closed)'
lesson_closed_now: '🔒 This lesson was closed by the teacher: you still see it, but cannot open it again once you leave it.'
class_banner: '**From your teacher:** {text}'
watch_note: 'Watching **{name}**''s ({number}) lab — read-only'
watch_failed: 'Could not open that student''s lab: {reason}'
watch_unavailable: 'connection refused: this server has no teacher''s room'
watch_signed_out: 'connection refused: sign in as a teacher to watch a student''s lab'
watch_not_yours: 'connection refused: that student is not in a class of yours'
intro_watch: "a student's lab as it is now: what you change here does not reach them and is not saved."
