id: 3
title: {pt: "Newton–Euler para um corpo rígido", en: "Newton–Euler for one rigid body"}
syllabus: 3
slides: [15, 17]
robot: free_box
lab:
  q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
  qd: [0.0, 0.0, 0.0, 4.0, 0.05, 0.05]
  controller: none
  gravity: false
  panels: [plots, matrices]
  plots: [energy]
steps:
  - id: eixo-maior
    text:
      pt: "Rotação em torno do eixo de maior momento (z, I₃ = 0,02167 kg·m²): 4 rad/s em yaw com 0,05 rad/s de perturbação em pitch e roll. A caixa gira firme; a perturbação só oscila."
      en: "Spin about the axis of largest moment (z, I₃ = 0.02167 kg·m²): 4 rad/s in yaw with a 0.05 rad/s perturbation in pitch and roll. The box spins steadily; the perturbation only oscillates."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.0, 0.0, 0.0, 4.0, 0.05, 0.05], controller: none, gravity: false, play: true}
  - id: eixo-menor
    text:
      pt: "Rotação em torno do eixo de menor momento (x, I₁ = 0,00833 kg·m²): 4 rad/s em roll. Também estável."
      en: "Spin about the axis of smallest moment (x, I₁ = 0.00833 kg·m²): 4 rad/s in roll. Stable too."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.0, 0.0, 0.0, 0.05, 0.05, 4.0], controller: none, gravity: false, play: true}
  - id: eixo-intermediario
    text:
      pt: "Rotação em torno do eixo intermediário (y, I₂ = 0,01667 kg·m²), posto na vertical (roll = 90°): 4 rad/s. Em poucos segundos a caixa capota e volta, periodicamente: (I₂ − I₃)(I₁ − I₂) > 0 na equação linearizada. (Com o eixo de giro na vertical, os ângulos yaw-pitch-roll do laboratório ficam longe de pitch = ±90°, onde essa descrição é singular.)"
      en: "Spin about the intermediate axis (y, I₂ = 0.01667 kg·m²), stood upright (roll = 90°): 4 rad/s. Within a few seconds the box flips over and back, periodically: (I₂ − I₃)(I₁ − I₂) > 0 in the linearised equation. (With the spin axis vertical, the lab's yaw-pitch-roll angles stay away from pitch = ±90°, where that description is singular.)"
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 1.5707963267948966], qd: [0.0, 0.0, 0.0, 4.0, -0.05, 0.05], controller: none, gravity: false, play: true}
  - id: conservacao
    text:
      pt: "Gire em torno de z com uma perturbação grande em roll (ω = (1,5; 0; 4) rad/s): a caixa bamboleia, ω muda o tempo todo pelo termo ω × I ω, mas K = ½ ωᵀ I ω fica constante no gráfico Energia — como também durante a cambalhota do passo anterior. Leia a deriva de E; em Simulação troque o integrador ou aumente Δt e compare."
      en: "Spin about z with a large roll perturbation (ω = (1.5, 0, 4) rad/s): the box wobbles, ω changes all the time through the ω × I ω term, yet K = ½ ωᵀ I ω stays constant in the Energy plot — as it also did during the previous step's tumble. Read the drift of E; in Simulation change the integrator or increase Δt and compare."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.0, 0.0, 0.0, 4.0, 0.0, 1.5], controller: none, gravity: false, play: true}
  - id: translacao-livre
    text:
      pt: "Com velocidade linear (0,2; 0; 0) m/s além da rotação: F = 0 ⇒ v_c constante, e o centro de massa segue em linha reta enquanto a caixa gira."
      en: "With a linear velocity (0.2, 0, 0) m/s on top of the spin: F = 0 ⇒ v_c constant, and the centre of mass moves in a straight line while the box spins."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.2, 0.0, 0.0, 4.0, 0.05, 0.05], controller: none, gravity: false, play: true}
exercises:
  - id: forca-centripeta
    text:
      pt: "A caixa (2 kg) tem o centro de massa em r_c = ({rx}, 0, 0) m a partir de O e gira em torno do eixo z fixo que passa por O, com ω = {w} rad/s constante (ângulos nulos, θ̈ = 0). Que força F_x a junta x precisa aplicar? (com sinal)"
      en: "The box (2 kg) has its centre of mass at r_c = ({rx}, 0, 0) m from O and spins about the fixed z axis through O at a constant ω = {w} rad/s (angles at zero, θ̈ = 0). What force F_x must joint x apply? (with its sign)"
    params:
      rx: {min: 0.05, max: 0.3, digits: 3}
      w: {min: 1.0, max: 5.0, digits: 2}
    answer:
      quantity: rnea
      q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
      qd: [0.0, 0.0, 0.0, w, 0.0, 0.0]
      qdd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      edits: {box: {com: [rx, 0.0, 0.0]}}
      entry: [0]
    unit: "N"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "Linha de cima de Newton–Euler em P, com v̇_P = 0 e ω̇ = 0: F = m ω × (ω × r_c)."
      en: "Top row of Newton–Euler about P, with v̇_P = 0 and ω̇ = 0: F = m ω × (ω × r_c)."
    solution:
      pt: "ω × (ω × r_c) = −ω² r_c para ω ⊥ r_c, logo F_x = −m ω² r_x = −2 · {w}² · {rx} = {answer} N (para dentro, rumo ao eixo)."
      en: "ω × (ω × r_c) = −ω² r_c for ω ⊥ r_c, so F_x = −m ω² r_x = −2 · {w}² · {rx} = {answer} N (inwards, towards the axis)."
  - id: torque-eixo-deslocado
    text:
      pt: "Mesma caixa, r_c = ({rx}, 0, 0) m, partindo do repouso nos ângulos nulos. Que torque a junta yaw (eixo z por O) precisa para dar ω̇ = {alpha} rad/s²?"
      en: "Same box, r_c = ({rx}, 0, 0) m, starting from rest at zero angles. What torque must the yaw joint (z axis through O) apply to give ω̇ = {alpha} rad/s²?"
    params:
      rx: {min: 0.05, max: 0.3, digits: 3}
      alpha: {min: 0.5, max: 5.0, digits: 2}
    answer:
      quantity: rnea
      q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
      qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      qdd: [0.0, 0.0, 0.0, alpha, 0.0, 0.0]
      edits: {box: {com: [rx, 0.0, 0.0]}}
      entry: [3]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "Linha de baixo de Newton–Euler em P com ω = 0 e v̇_P = 0: τ_P = I^P ω̇, e I^P_zz = I^c_zz + m r_x² (eixos paralelos)."
      en: "Bottom row of Newton–Euler about P with ω = 0 and v̇_P = 0: τ_P = I^P ω̇, and I^P_zz = I^c_zz + m r_x² (parallel axes)."
    solution:
      pt: "τ = (0,021667 + 2 · {rx}²) · {alpha} = {answer} N·m. (A junta y também trabalha: F_y = m r_x ω̇ acelera o centro de massa tangencialmente.)"
      en: "τ = (0.021667 + 2 · {rx}²) · {alpha} = {answer} N·m. (Joint y works too: F_y = m r_x ω̇ accelerates the centre of mass tangentially.)"
  - id: precessao
    text:
      pt: "Um disco tem I₁ = I₂ = 0,05 kg·m² e I₃ = 0,08 kg·m² (eixo de simetria z). Gira livre com ω = (0,3; 0; {w3}) rad/s nos eixos do corpo. Com que taxa (ω₁, ω₂) gira em torno de z, vista do corpo?"
      en: "A disc has I₁ = I₂ = 0.05 kg·m² and I₃ = 0.08 kg·m² (symmetry axis z). It spins freely with ω = (0.3, 0, {w3}) rad/s in body axes. At what rate does (ω₁, ω₂) turn about z, seen from the body?"
    params:
      w3: {min: 1.0, max: 10.0, digits: 2}
    answer:
      quantity: closed.precession_rate
      inertia: [[0.05, 0.0, 0.0], [0.0, 0.05, 0.0], [0.0, 0.0, 0.08]]
      w: [0.3, 0.0, w3]
    unit: "rad/s"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "Com I₁ = I₂ as equações de Euler dão ω₃ constante e ω̇₁ = −Ω_p ω₂, ω̇₂ = Ω_p ω₁, com Ω_p = (I₃ − I₁)/I₁ · ω₃."
      en: "With I₁ = I₂ Euler's equations give ω₃ constant and ω̇₁ = −Ω_p ω₂, ω̇₂ = Ω_p ω₁, with Ω_p = (I₃ − I₁)/I₁ · ω₃."
    solution:
      pt: "Ω_p = (0,08 − 0,05)/0,05 · {w3} = 0,6 · {w3} = {answer} rad/s (não depende de ω₁)."
      en: "Ω_p = (0.08 − 0.05)/0.05 · {w3} = 0.6 · {w3} = {answer} rad/s (it does not depend on ω₁)."
checks:
  - id: newton-euler-vs-lagrange
    text:
      pt: "τ por Newton–Euler recursivo = M θ̈ + C θ̇ + G (Lagrange, C de Christoffel) para a caixa livre num estado qualquer."
      en: "τ by recursive Newton–Euler = M θ̈ + C θ̇ + G (Lagrange, Christoffel C) for the free box at an arbitrary state."
    a: {quantity: rnea, q: [0.1, -0.2, 0.5, 0.4, -0.3, 0.7], qd: [0.5, -0.3, 0.2, 1.2, -0.8, 2.0], qdd: [0.3, 0.1, -0.2, 0.5, -1.0, 0.8]}
    b: {quantity: lagrange_tau, q: [0.1, -0.2, 0.5, 0.4, -0.3, 0.7], qd: [0.5, -0.3, 0.2, 1.2, -0.8, 2.0], qdd: [0.3, 0.1, -0.2, 0.5, -1.0, 0.8], form: christoffel}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: aba-vs-matriz
    text:
      pt: "θ̈ pelos corpos articulados (ABA) = M⁻¹(τ − C θ̇ − G) para a mesma caixa (M é mal condicionada pelas inércias pequenas: tolerância 1e-10)."
      en: "θ̈ by articulated bodies (ABA) = M⁻¹(τ − C θ̇ − G) for the same box (M is ill-conditioned by the small inertias: tolerance 1e-10)."
    a: {quantity: aba, q: [0.1, -0.2, 0.5, 0.4, -0.3, 0.7], qd: [0.5, -0.3, 0.2, 1.2, -0.8, 2.0], tau: [0.1, 0.2, -0.3, 0.01, 0.02, -0.01]}
    b: {quantity: mass_matrix_forward, q: [0.1, -0.2, 0.5, 0.4, -0.3, 0.7], qd: [0.5, -0.3, 0.2, 1.2, -0.8, 2.0], tau: [0.1, 0.2, -0.3, 0.01, 0.02, -0.01]}
    tolerance: {rel: 1.0e-10, abs: 1.0e-10}
  - id: centripeta
    text:
      pt: "Caixa com r_c = (0,2; 0; 0) m girando a 3 rad/s em torno de z por O: a força na junta x do Newton–Euler = −m ω² r_x = −3,6 N."
      en: "Box with r_c = (0.2, 0, 0) m spinning at 3 rad/s about z through O: the joint-x force from Newton–Euler = −m ω² r_x = −3.6 N."
    a:
      quantity: rnea
      q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
      qd: [0.0, 0.0, 0.0, 3.0, 0.0, 0.0]
      qdd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      edits: {box: {com: [0.2, 0.0, 0.0]}}
      entry: [0]
    b: {value: -3.6}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: torque-vs-eixos-paralelos
    text:
      pt: "Com ω = 0 e ω̇ = 1 rad/s² em yaw, o torque de Newton–Euler em P é I^P_zz; confere com o teorema dos eixos paralelos (r_c = (0,2; 0; 0) m)."
      en: "With ω = 0 and ω̇ = 1 rad/s² in yaw, the Newton–Euler torque about P is I^P_zz; it matches the parallel-axis theorem (r_c = (0.2, 0, 0) m)."
    a:
      quantity: rnea
      q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
      qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      qdd: [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]
      edits: {box: {com: [0.2, 0.0, 0.0]}}
      entry: [3]
    b:
      quantity: closed.parallel_axis
      mass: 2.0
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      r: [0.2, 0.0, 0.0]
      entry: [2, 2]
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: energia-eixo-intermediario
    text:
      pt: "Sem torque, girando em torno do eixo intermediário (capotando), a deriva relativa de K = ½ ωᵀ I ω em 10 s com Δt = 1 ms fica abaixo de 1e-6."
      en: "Torque-free, spinning about the intermediate axis (tumbling), the relative drift of K = ½ ωᵀ I ω over 10 s with Δt = 1 ms stays below 1e-6."
    a:
      quantity: rigid_body.energy_drift
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      w: [0.05, 4.0, 0.05]
      duration: 10.0
      dt: 0.001
    b: {value: 0.0}
    tolerance: {abs: 1.0e-6}
  - id: momento-eixo-intermediario
    text:
      pt: "No mesmo movimento, a deriva relativa do momento angular R I ω (eixos do mundo) fica abaixo de 1e-6."
      en: "In the same motion, the relative drift of the angular momentum R I ω (world axes) stays below 1e-6."
    a:
      quantity: rigid_body.momentum_drift
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      w: [0.05, 4.0, 0.05]
      duration: 10.0
      dt: 0.001
    b: {value: 0.0}
    tolerance: {abs: 1.0e-6}
  - id: precessao-fechada-vs-simulada
    text:
      pt: "Cilindro comprido com I₁ = I₂ = 0,02 e I₃ = 0,01 kg·m², ω = (1; 0; 5) rad/s: a taxa de precessão (I₃ − I₁)/I₁ · ω₃ = −2,5 rad/s = a taxa medida na simulação."
      en: "Long cylinder with I₁ = I₂ = 0.02 and I₃ = 0.01 kg·m², ω = (1, 0, 5) rad/s: the precession rate (I₃ − I₁)/I₁ · ω₃ = −2.5 rad/s = the rate measured in the simulation."
    a:
      quantity: closed.precession_rate
      inertia: [[0.02, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.01]]
      w: [1.0, 0.0, 5.0]
    b:
      quantity: rigid_body.precession_rate
      inertia: [[0.02, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.01]]
      w: [1.0, 0.0, 5.0]
    tolerance: {rel: 1.0e-6, abs: 1.0e-9}
