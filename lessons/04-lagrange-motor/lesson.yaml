id: 4
title: {pt: "Lagrange: motor CC com redução e carga", en: "Lagrange: a DC motor with a gearbox and a load"}
syllabus: 4
slides: [18, 20]
robot: pendulum_motor
lab:
  q: [0.2]
  qd: [0.0]
  controller: none
  gravity: true
  friction: false
  rotor: true
  panels: [matrices, plots, split, editor]
  plots: [theta, energy]
steps:
  - id: oscilacao-com-rotor
    text:
      pt: "Solte o pêndulo de θ = 0,2 rad com o rotor ligado. Em Matrizes ao vivo, M = I₂ + I_m K_r² = 0,27 + 0,25 = 0,52 kg·m². No gráfico θ(t), o período fica perto de 2π √(0,52/4,905) ≈ 2,05 s."
      en: "Release the pendulum from θ = 0.2 rad with the rotor on. In Live matrices, M = I₂ + I_m K_r² = 0.27 + 0.25 = 0.52 kg·m². On the θ(t) plot the period is close to 2π √(0.52/4.905) ≈ 2.05 s."
    setup: {q: [0.2], qd: [0.0], controller: none, gravity: true, rotor: true, play: true}
  - id: sem-rotor
    text:
      pt: "Agora com a inércia do rotor desligada (painel Física): M = 0,27 kg·m² e o período cai para ≈ 1,47 s. A inércia refletida I_m K_r² deixava o pêndulo quase 40 % mais lento."
      en: "Now with the rotor inertia switched off (Physics panel): M = 0.27 kg·m² and the period drops to ≈ 1.47 s. The reflected inertia I_m K_r² made the pendulum almost 40 % slower."
    setup: {q: [0.2], qd: [0.0], controller: none, gravity: true, rotor: false, play: true}
  - id: energia
    text:
      pt: "Solte de θ = 1,0 rad, sem atrito e com o rotor: no gráfico Energia K e P trocam energia e E = K + P fica plana. P não parte de zero: o laboratório mede a altura a partir da base, o que só soma uma constante."
      en: "Release from θ = 1.0 rad, without friction and with the rotor: in the Energy plot K and P trade energy and E = K + P stays flat. P does not start at zero: the lab measures height from the base, which only adds a constant."
    setup: {q: [1.0], qd: [0.0], controller: none, gravity: true, friction: false, rotor: true, play: true}
  - id: mudar-carga
    text:
      pt: "No Editor de inércia, elo load, ponha r_c = (0, 0, −0,25) m e aplique. I₂ = 0,02 + 0,0625 = 0,0825 kg·m² e M g l = 2,45 N·m; a parte refletida, 0,25 kg·m², agora é três vezes a da carga. Solte de novo e compare o período."
      en: "In the Inertia editor, link load, set r_c = (0, 0, −0.25) m and apply. I₂ = 0.02 + 0.0625 = 0.0825 kg·m² and M g l = 2.45 N·m; the reflected part, 0.25 kg·m², is now three times the load's. Release again and compare the period."
    setup: {q: [0.2], qd: [0.0], controller: none, gravity: true, rotor: true}
  - id: segurar-horizontal
    text:
      pt: "Pose horizontal, θ = π/2, com torque manual: aplique τ = M g l = 4,905 N·m e o pêndulo fica parado (θ̈ = 0). Na Decomposição do torque, τ = G e M θ̈ = 0."
      en: "Horizontal pose, θ = π/2, with manual torque: apply τ = M g l = 4.905 N·m and the pendulum stays still (θ̈ = 0). In the Torque split, τ = G and M θ̈ = 0."
    setup: {q: [1.5707963267948966], qd: [0.0], controller: manual, gravity: true, rotor: true, play: true}
exercises:
  - id: inercia-equivalente
    text:
      pt: "Troque a carga: massa M = {M} kg com o centro de massa em r_c = (0, 0, {zc}) m no referencial do elo, isto é, a l = −z_c abaixo do pivô em θ = 0 (a inércia da carga em torno do seu centro de massa continua 0,02 kg·m²). Com I_m = 10⁻⁴ kg·m² e K_r = 50, calcule a inércia equivalente I₂ + I_m K_r² vista pela junta."
      en: "Change the load: mass M = {M} kg with its centre of mass at r_c = (0, 0, {zc}) m in the link's frame, that is l = −z_c below the pivot at θ = 0 (the load's inertia about its own centre of mass stays 0.02 kg·m²). With I_m = 10⁻⁴ kg·m² and K_r = 50, compute the equivalent inertia I₂ + I_m K_r² seen at the joint."
    params:
      M: {min: 0.5, max: 3.0, digits: 2}
      zc: {min: -0.8, max: -0.2, digits: 3}
    answer:
      quantity: mass_matrix
      q: [0.0]
      edits: {load: {mass: M, com: [0.0, 0.0, zc]}}
      entry: [0, 0]
    unit: "kg·m²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "K = ½ (I₂ + I_m K_r²) θ̇²; I₂ vem dos eixos paralelos: I₂ = I_c + M l²."
      en: "K = ½ (I₂ + I_m K_r²) θ̇²; I₂ comes from the parallel axes: I₂ = I_c + M l²."
    solution:
      pt: "I₂ = 0,02 + {M} · ({zc})², I_m K_r² = 10⁻⁴ · 50² = 0,25; a soma é {answer} kg·m²."
      en: "I₂ = 0.02 + {M} · ({zc})², I_m K_r² = 10⁻⁴ · 50² = 0.25; the sum is {answer} kg·m²."
  - id: torque-estatico
    text:
      pt: "Com a carga trocada (M = {M} kg, r_c = (0, 0, {zc}) m, ou seja l = −z_c), que torque τ segura o pêndulo parado em θ = {th} rad? Use g = 9,81 m/s²."
      en: "With the changed load (M = {M} kg, r_c = (0, 0, {zc}) m, so l = −z_c), what torque τ holds the pendulum still at θ = {th} rad? Use g = 9.81 m/s²."
    params:
      M: {min: 0.5, max: 3.0, digits: 2}
      zc: {min: -0.8, max: -0.2, digits: 3}
      th: {min: 0.2, max: 2.5, digits: 2}
    answer:
      quantity: gravity_vector
      q: [th]
      edits: {load: {mass: M, com: [0.0, 0.0, zc]}}
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "Parado, θ̇ = θ̈ = 0 e a equação de Lagrange fica M g l sen θ = τ (o termo ∂P/∂θ)."
      en: "At rest, θ̇ = θ̈ = 0 and Lagrange's equation reduces to M g l sin θ = τ (the ∂P/∂θ term)."
    solution:
      pt: "τ = {M} · 9,81 · (−({zc})) · sen({th}) = {answer} N·m."
      en: "τ = {M} · 9.81 · (−({zc})) · sin({th}) = {answer} N·m."
  - id: torque-aceleracao
    text:
      pt: "Com a carga original (M = 1 kg, l = 0,5 m, I₂ = 0,27 kg·m²) e o rotor, o pêndulo está parado em θ = {th} rad. Que torque τ dá θ̈ = {a} rad/s² nesse instante?"
      en: "With the original load (M = 1 kg, l = 0.5 m, I₂ = 0.27 kg·m²) and the rotor, the pendulum is at rest at θ = {th} rad. What torque τ gives θ̈ = {a} rad/s² at that instant?"
    params:
      th: {min: -1.5, max: 1.5, digits: 2}
      a: {min: -5.0, max: 5.0, digits: 2}
    answer:
      quantity: rnea
      q: [th]
      qd: [0.0]
      qdd: [a]
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "(I₂ + I_m K_r²) θ̈ + M g l sen θ = τ, com I₂ + I_m K_r² = 0,52 kg·m²."
      en: "(I₂ + I_m K_r²) θ̈ + M g l sin θ = τ, with I₂ + I_m K_r² = 0.52 kg·m²."
    solution:
      pt: "τ = 0,52 · {a} + 1 · 9,81 · 0,5 · sen({th}) = {answer} N·m."
      en: "τ = 0.52 · {a} + 1 · 9.81 · 0.5 · sin({th}) = {answer} N·m."
checks:
  - id: inercia-equivalente
    text:
      pt: "A matriz de massa do motor geral (rotor somado como I_m N² h hᵀ ao elo) = a forma fechada I₂ + I_m K_r² = 0,27 + 0,25 = 0,52 kg·m², em qualquer θ."
      en: "The general engine's mass matrix (rotor added as I_m N² h hᵀ to the link) = the closed form I₂ + I_m K_r² = 0.27 + 0.25 = 0.52 kg·m², at any θ."
    a: {quantity: mass_matrix, q: [0.7], entry: [0, 0]}
    b: {value: 0.52}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: motor-sozinho
    text:
      pt: "Tirando a carga (massa 1e-9 kg no eixo, inércia 1e-12 kg·m²), o que sobra na junta é a inércia refletida I_m K_r² do arquivo do robô."
      en: "Taking the load away (mass 1e-9 kg on the axis, inertia 1e-12 kg·m²), what is left at the joint is the reflected inertia I_m K_r² of the robot's file."
    a: {quantity: closed.reflected_inertia}
    b:
      quantity: mass_matrix
      q: [0.3]
      edits: {load: {mass: 1.0e-9, com: [0.0, 0.0, 0.0], inertia: [[1.0e-12, 0.0, 0.0], [0.0, 1.0e-12, 0.0], [0.0, 0.0, 1.0e-12]]}}
      entry: [0, 0]
    tolerance: {abs: 1.0e-10}
  - id: torque-forma-fechada
    text:
      pt: "Newton–Euler do motor geral na horizontal (θ = π/2, θ̇ = 0, θ̈ = 2 rad/s²) = (I₂ + I_m K_r²) θ̈ + M g l sen θ = 0,52 · 2 + 4,905 = 5,945 N·m."
      en: "The general engine's Newton–Euler at the horizontal (θ = π/2, θ̇ = 0, θ̈ = 2 rad/s²) = (I₂ + I_m K_r²) θ̈ + M g l sin θ = 0.52 · 2 + 4.905 = 5.945 N·m."
    a: {quantity: rnea, q: [1.5707963267948966], qd: [0.0], qdd: [2.0]}
    b: {value: [5.945]}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: gravidade-forma-fechada
    text:
      pt: "G(θ) do motor geral em θ = 0,6 rad = M g l sen θ = 4,905 · sen 0,6."
      en: "The general engine's G(θ) at θ = 0.6 rad = M g l sin θ = 4.905 · sin 0.6."
    a: {quantity: gravity_vector, q: [0.6]}
    b: {value: [2.7695713320026485]}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: newton-euler-vs-lagrange
    text:
      pt: "τ por Newton–Euler recursivo = M θ̈ + C θ̇ + G pela equação de Lagrange, em movimento (θ̇ ≠ 0)."
      en: "τ by recursive Newton–Euler = M θ̈ + C θ̇ + G from Lagrange's equation, in motion (θ̇ ≠ 0)."
    a: {quantity: rnea, q: [0.6], qd: [1.5], qdd: [2.0]}
    b: {quantity: lagrange_tau, q: [0.6], qd: [1.5], qdd: [2.0], form: slides}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: energia-cinetica-rotor
    text:
      pt: "K somado corpo a corpo (carga + rotor) = ½ θ̇ᵀ M θ̇ = ½ (I₂ + I_m K_r²) θ̇²."
      en: "K summed body by body (load + rotor) = ½ θ̇ᵀ M θ̇ = ½ (I₂ + I_m K_r²) θ̇²."
    a: {quantity: kinetic_energy, q: [0.4], qd: [2.0]}
    b: {quantity: kinetic_energy_matrix, q: [0.4], qd: [2.0]}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: energia-conservada
    text:
      pt: "Sem torque e sem atrito, solto de θ = 1 rad, E = K + P varia menos de 1e-6 J em 5 s (RK4, Δt = 1 ms)."
      en: "With no torque and no friction, released from θ = 1 rad, E = K + P changes by less than 1e-6 J over 5 s (RK4, Δt = 1 ms)."
    a: {quantity: simulate.energy_drift, q: [1.0], qd: [0.0], duration: 5.0, dt: 0.001, method: rk4, controller: none}
    b: {value: 0.0}
    tolerance: {abs: 1.0e-6}
