id: 8
title: {pt: "Modelo mais completo: atrito, forças externas e motores", en: "A fuller model: friction, external forces and motors"}
syllabus: 8
slides: [32, 32]
# The Puma 560 is the library robot with all three effects of slide 32 in its robot.yaml:
# viscous friction F, rotor inertias with reductions, and an end-effector frame (tool) with a
# lever arm for f_ext. The exercises use the one-joint pendulum_motor (robot: in each answer),
# where the reflected inertia is a hand computation.
robot: puma560
symbolic: {robot: pendulum_motor, show: [M, G]}
lab:
  q: [0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0]
  qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  c_form: christoffel
  controller: none
  gravity: true
  friction: true
  rotor: true
  panels: [matrices, split, plots]
  plots: [theta, energy, power]

steps:
  - id: with-rotors
    text:
      pt: "Puma 560 parado na pose nominal, com a inércia dos rotores ligada. No painel de matrizes: M₂₂ ≈ 5,16, M₄₄ ≈ 0,29 e M₆₆ ≈ 0,19 kg·m²; κ(M) ≈ 58."
      en: "Puma 560 at rest in the nominal pose, with rotor inertia on. In the matrices panel: M₂₂ ≈ 5.16, M₄₄ ≈ 0.29 and M₆₆ ≈ 0.19 kg·m²; κ(M) ≈ 58."
    setup: {q: [0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0], qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], rotor: true, friction: true, controller: none, play: false}
  - id: without-rotors
    text:
      pt: "A mesma pose sem os rotores (I_m = 0): M₂₂ ≈ 2,09, M₄₄ ≈ 0,002 e M₆₆ quase zero; κ(M) salta para cerca de 77 000. A inércia refletida I_m N² domina o punho."
      en: "The same pose without the rotors (I_m = 0): M₂₂ ≈ 2.09, M₄₄ ≈ 0.002 and M₆₆ nearly zero; κ(M) jumps to about 77 000. The reflected inertia I_m N² dominates the wrist."
    setup: {q: [0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0], qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], rotor: false, friction: true, controller: none, play: false}
  - id: friction-fall
    text:
      pt: "Solte o braço com τ = 0, rotores e atrito ligados. Ele cai devagar; E desce e, no gráfico de potência, dE/dt acompanha θ̇ᵀτ − θ̇ᵀFθ̇ = −θ̇ᵀFθ̇. Veja a linha F θ̇ na decomposição do torque."
      en: "Let the arm go with τ = 0, rotors and friction on. It sinks slowly; E goes down and, in the power plot, dE/dt follows θ̇ᵀτ − θ̇ᵀFθ̇ = −θ̇ᵀFθ̇. Look at the F θ̇ row of the torque split."
    setup: {q: [0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0], qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], rotor: true, friction: true, controller: none, play: true}
  - id: no-friction
    text:
      pt: "O mesmo, sem atrito: o braço balança muito mais depressa e E = K + P fica plana (só a deriva do integrador)."
      en: "The same without friction: the arm swings much faster and E = K + P stays flat (only the integrator's drift)."
    setup: {q: [0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0], qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], rotor: true, friction: false, controller: none, play: true}
  - id: end-effector-force
    text:
      pt: "PD + gravidade segura o braço na pose de partida. Agora ligue “Força no efetuador f_ext” na pasta Física (0, 0, −10 N: a ferramenta empurra para baixo). A decomposição do torque ganha a linha −Jᵀf_ext, com Jᵀf_ext ≈ (0; −5,96; −2,91; 0; 0; 0) N·m, e o braço cede até K_p e = Jᵀf_ext."
      en: "PD + gravity holds the arm at the start pose. Now switch on “End-effector force f_ext” in the Physics folder (0, 0, −10 N: the tool pushes down). The torque split gains the row −Jᵀf_ext, with Jᵀf_ext ≈ (0, −5.96, −2.91, 0, 0, 0) N·m, and the arm gives way until K_p e = Jᵀf_ext."
    setup: {q: [0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0], qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], rotor: true, friction: true, controller: pd_gravity, gains: {K_p: 50.0, K_d: 10.0}, play: true}

exercises:
  - id: pendulum-torque
    text:
      pt: "Pêndulo com motor (robô pendulum_motor): rotor I_m = 1·10⁻⁴ kg·m², redução K_r = 50; carga de massa M = {m} kg com centro de massa a l = 0,5 m do pivô e inércia 0,02 kg·m² em torno dele. Que torque τ a junta precisa em θ = {q} rad, θ̇ = 0, para dar θ̈ = {a} rad/s²? (g = 9,81 m/s²)"
      en: "Motor-driven pendulum (robot pendulum_motor): rotor I_m = 1·10⁻⁴ kg·m², reduction K_r = 50; load of mass M = {m} kg with its centre of mass at l = 0.5 m from the pivot and inertia 0.02 kg·m² about it. What torque τ does the joint need at θ = {q} rad, θ̇ = 0, to give θ̈ = {a} rad/s²? (g = 9.81 m/s²)"
    params:
      m: {min: 0.5, max: 3.0, digits: 2}
      q: {min: -1.5, max: 1.5, digits: 2}
      a: {min: -5.0, max: 5.0, digits: 2}
    answer:
      robot: pendulum_motor
      quantity: rnea
      q: [q]
      qd: [0.0]
      qdd: [a]
      edits: {load: {mass: m}}
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "(I₂ + I_m K_r²) θ̈ + M g l sen θ = τ, com I₂ = 0,02 + M l² (eixos paralelos) e I_m K_r² a inércia refletida do rotor."
      en: "(I₂ + I_m K_r²) θ̈ + M g l sin θ = τ, with I₂ = 0.02 + M l² (parallel axes) and I_m K_r² the rotor's reflected inertia."
    solution:
      pt: "I₂ = 0,02 + {m} · 0,25; I_m K_r² = 10⁻⁴ · 2500 = 0,25 kg·m²; τ = (I₂ + 0,25) · {a} + {m} · 9,81 · 0,5 · sen({q}) = {answer} N·m."
      en: "I₂ = 0.02 + {m} · 0.25; I_m K_r² = 10⁻⁴ · 2500 = 0.25 kg·m²; τ = (I₂ + 0.25) · {a} + {m} · 9.81 · 0.5 · sin({q}) = {answer} N·m."

  - id: pendulum-acceleration
    text:
      pt: "O mesmo pêndulo com motor, carga original (M = 1 kg, l = 0,5 m, I₂ = 0,27 kg·m² em torno do pivô), parado em θ = {q} rad. O motor aplica τ = {t} N·m. Qual é a aceleração θ̈ no instante inicial?"
      en: "The same motor-driven pendulum, original load (M = 1 kg, l = 0.5 m, I₂ = 0.27 kg·m² about the pivot), at rest at θ = {q} rad. The motor applies τ = {t} N·m. What is the acceleration θ̈ at that instant?"
    params:
      q: {min: -1.5, max: 1.5, digits: 2}
      t: {min: -6.0, max: 6.0, digits: 2}
    answer:
      robot: pendulum_motor
      quantity: aba
      q: [q]
      qd: [0.0]
      tau: [t]
      entry: [0]
    unit: "rad/s²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "Dinâmica direta de uma junta: θ̈ = (τ − M g l sen θ) / (I₂ + I_m K_r²). Não esqueça o rotor."
      en: "One-joint forward dynamics: θ̈ = (τ − M g l sin θ) / (I₂ + I_m K_r²). Do not forget the rotor."
    solution:
      pt: "θ̈ = ({t} − 4,905 · sen({q})) / (0,27 + 0,25) = {answer} rad/s². Sem o rotor o denominador seria 0,27, e a aceleração quase o dobro."
      en: "θ̈ = ({t} − 4.905 · sin({q})) / (0.27 + 0.25) = {answer} rad/s². Without the rotor the denominator would be 0.27, and the acceleration nearly twice as large."

  - id: pendulum-inertia
    text:
      pt: "No pêndulo com motor (M = 1 kg, inércia 0,02 kg·m² em torno do centro de massa, rotor I_m = 1·10⁻⁴ kg·m², K_r = 50), o centro de massa da carga é movido para r_c = (0; 0; {zc}) m no referencial do elo (o pivô na origem). Quanto vale a inércia total M(θ) vista pela junta?"
      en: "On the motor-driven pendulum (M = 1 kg, inertia 0.02 kg·m² about the centre of mass, rotor I_m = 1·10⁻⁴ kg·m², K_r = 50), the load's centre of mass is moved to r_c = (0, 0, {zc}) m in the link frame (pivot at the origin). What is the total inertia M(θ) seen by the joint?"
    params:
      zc: {min: -0.9, max: -0.1, digits: 3}
    answer:
      robot: pendulum_motor
      quantity: mass_matrix
      q: [0.0]
      edits: {load: {com: [0.0, 0.0, zc]}}
      entry: [0, 0]
    unit: "kg·m²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "I_i^i = I_c + m(‖r_c‖² 𝓘 − r_c r_cᵀ) + I_m N² h hᵀ, lido na direção do eixo h da junta."
      en: "I_i^i = I_c + m(‖r_c‖² 𝓘 − r_c r_cᵀ) + I_m N² h hᵀ, read along the joint axis h."
    solution:
      pt: "M = 0,02 + 1 · ({zc})² + 10⁻⁴ · 50² = {answer} kg·m²."
      en: "M = 0.02 + 1 · ({zc})² + 10⁻⁴ · 50² = {answer} kg·m²."

checks:
  - id: puma-newton-euler-vs-lagrange
    text:
      pt: "Modelo completo do Puma 560 (atrito viscoso e rotores): τ por Newton–Euler recursivo = M θ̈ + C θ̇ + F θ̇ + G por Lagrange."
      en: "Full Puma 560 model (viscous friction and rotors): τ by recursive Newton–Euler = M θ̈ + C θ̇ + F θ̇ + G by Lagrange."
    a: {quantity: rnea, q: [0.024, 0.901, -0.712, 0.897, -0.376, -0.153], qd: [0.655, -0.182, 0.099, -0.945, 0.507, 0.076], qdd: [-0.341, 0.577, -0.394, -0.093, -0.732, -0.194]}
    b: {quantity: lagrange_tau, q: [0.024, 0.901, -0.712, 0.897, -0.376, -0.153], qd: [0.655, -0.182, 0.099, -0.945, 0.507, 0.076], qdd: [-0.341, 0.577, -0.394, -0.093, -0.732, -0.194], form: slides}
    tolerance: 1.0e-10
  - id: puma-aba-vs-mass-matrix
    text:
      pt: "Dinâmica direta do Puma 560 com atrito e rotores: corpos articulados (ABA) = M⁻¹(τ − Cθ̇ − Fθ̇ − G)."
      en: "Puma 560 forward dynamics with friction and rotors: articulated bodies (ABA) = M⁻¹(τ − Cθ̇ − Fθ̇ − G)."
    a: {quantity: aba, q: [0.024, 0.901, -0.712, 0.897, -0.376, -0.153], qd: [0.655, -0.182, 0.099, -0.945, 0.507, 0.076], tau: [2.0, 20.0, -1.0, 0.5, 0.1, -0.1]}
    b: {quantity: mass_matrix_forward, q: [0.024, 0.901, -0.712, 0.897, -0.376, -0.153], qd: [0.655, -0.182, 0.099, -0.945, 0.507, 0.076], tau: [2.0, 20.0, -1.0, 0.5, 0.1, -0.1]}
    tolerance: 1.0e-10
  - id: pendulum-reflected-inertia
    text:
      pt: "Inércia refletida do rotor do pêndulo: I_m K_r² = 10⁻⁴ · 50² = 0,25 kg·m²."
      en: "Reflected inertia of the pendulum's rotor: I_m K_r² = 10⁻⁴ · 50² = 0.25 kg·m²."
    a: {quantity: closed.reflected_inertia, robot: pendulum_motor}
    b: {value: 0.25}
    tolerance: 1.0e-12
  - id: pendulum-mass-matrix
    text:
      pt: "M do pêndulo com motor pelo motor geral (rotor dobrado em I_i^i) = I₂ + I_m K_r² = 0,02 + 1 · 0,5² + 0,25 = 0,52 kg·m²."
      en: "M of the motor-driven pendulum from the general engine (rotor folded into I_i^i) = I₂ + I_m K_r² = 0.02 + 1 · 0.5² + 0.25 = 0.52 kg·m²."
    a: {quantity: mass_matrix, robot: pendulum_motor, q: [0.3]}
    b: {value: [[0.52]]}
    tolerance: 1.0e-12
  - id: pendulum-torque-closed-form
    text:
      pt: "Newton–Euler no pêndulo com motor = (I₂ + I_m K_r²) θ̈ + M g l sen θ em θ = 0,3 rad, θ̈ = 2 rad/s²: 0,52 · 2 + 4,905 · sen 0,3 = 2,489527 N·m."
      en: "Newton–Euler on the motor-driven pendulum = (I₂ + I_m K_r²) θ̈ + M g l sin θ at θ = 0.3 rad, θ̈ = 2 rad/s²: 0.52 · 2 + 4.905 · sin 0.3 = 2.489527 N·m."
    a: {quantity: rnea, robot: pendulum_motor, q: [0.3], qd: [0.0], qdd: [2.0]}
    b: {value: [2.4895266136738705]}
    tolerance: 1.0e-12
  - id: pendulum-energy-with-rotor
    text:
      pt: "A inércia do rotor não quebra a conservação: pêndulo com motor, τ = 0, sem atrito, E(t) − E(0) ≈ 0 em 5 s (RK4, Δt = 1 ms)."
      en: "The rotor inertia does not break conservation: motor-driven pendulum, τ = 0, no friction, E(t) − E(0) ≈ 0 over 5 s (RK4, Δt = 1 ms)."
    a: {quantity: simulate.energy_drift, robot: pendulum_motor, q: [1.0], qd: [0.0], duration: 5.0, dt: 0.001, method: rk4, controller: none}
    b: {value: 0.0}
    tolerance: 1.0e-6
