id: 9
title: {pt: "Dinâmica inversa e direta", en: "Inverse and forward dynamics"}
syllabus: 9
slides: [33, 34]
robot: planar_2r
lab:
  q: [0.4, -0.9]
  qd: [0.0, 0.0]
  c_form: slides
  controller: none
  gains: {K_p: 100.0, K_d: 20.0}
  gravity: true
  panels: [split, matrices, plots]
  plots: [theta, energy]

steps:
  - id: simulation-is-forward-dynamics
    text:
      pt: "τ = 0: a simulação é a dinâmica direta, θ̈ = M⁻¹(τ − Cθ̇ − G), integrada passo a passo. Na decomposição do torque, M θ̈ + C θ̇ + G = τ = 0 a cada instante; o resíduo é só arredondamento."
      en: "τ = 0: the simulation is the forward dynamics, θ̈ = M⁻¹(τ − Cθ̇ − G), integrated step by step. In the torque split, M θ̈ + C θ̇ + G = τ = 0 at every instant; the residual is rounding only."
    setup: {q: [0.4, -0.9], qd: [0.0, 0.0], controller: none, play: true}
  - id: computed-torque
    text:
      pt: "Torque calculado, τ = M v + C θ̇ + G com v = θ̈_d + K_d ė + K_p e (K_p = 100 s⁻², K_d = 20 s⁻¹, amortecimento crítico). No gráfico de θ, θ e θ_d se sobrepõem depois de um transitório curto; na decomposição, τ é exatamente M θ̈ + C θ̇ + G."
      en: "Computed torque, τ = M v + C θ̇ + G with v = θ̈_d + K_d ė + K_p e (K_p = 100 s⁻², K_d = 20 s⁻¹, critical damping). In the θ plot, θ and θ_d lie on top of each other after a short transient; in the split, τ is exactly M θ̈ + C θ̇ + G."
    setup: {q: [0.4, -0.9], qd: [0.0, 0.0], controller: computed_torque, gains: {K_p: 100.0, K_d: 20.0}, play: true}
  - id: wrong-model
    text:
      pt: "Mesmo controlador; agora ponha “Erro de modelo: massa do último elo” em +20 %. O controlador usa M̂, Ĉ, Ĝ errados, θ̈ ≠ v, e aparece um erro de rastreamento visível no gráfico de θ. Volte a 0 % e ele some."
      en: "Same controller; now set “Model error: mass of the last link” to +20 %. The controller uses wrong M̂, Ĉ, Ĝ, θ̈ ≠ v, and a visible tracking error appears in the θ plot. Set it back to 0 % and it goes away."
    setup: {q: [0.4, -0.9], qd: [0.0, 0.0], controller: computed_torque, gains: {K_p: 100.0, K_d: 20.0}, play: true}
  - id: pd-gravity
    text:
      pt: "PD + gravidade, τ = K_p e − K_d θ̇ + Ĝ(θ), com um empurrão inicial θ̇ = (2; −2) rad/s. Sem M nem C na lei o braço volta à pose de partida; para seguir uma referência que se move seria preciso a dinâmica inversa completa."
      en: "PD + gravity, τ = K_p e − K_d θ̇ + Ĝ(θ), with an initial push θ̇ = (2, −2) rad/s. With no M or C in the law the arm returns to the start pose; tracking a moving reference would need the full inverse dynamics."
    setup: {q: [0.4, -0.9], qd: [2.0, -2.0], controller: pd_gravity, gains: {K_p: 50.0, K_d: 10.0}, play: true}
  - id: two-forward-routes
    text:
      pt: "τ = 0 de novo. Na pasta Simulação, troque “Dinâmica direta θ̈ =” entre ABA e M⁻¹(τ − Cθ̇ − Fθ̇ − G): os dois caminhos dão o mesmo θ̈, e o movimento é o mesmo até o arredondamento."
      en: "τ = 0 again. In the Simulation folder, switch “Forward dynamics θ̈ =” between ABA and M⁻¹(τ − Cθ̇ − Fθ̇ − G): both routes give the same θ̈, and the motion is the same up to rounding."
    setup: {q: [0.4, -0.9], qd: [0.0, 0.0], controller: none, play: true}

exercises:
  - id: tau2-inverse
    text:
      pt: "Dinâmica inversa do braço 2R do laboratório (π₂ = 0,6 kg·m², π₃ = 0,32045 kg·m², π₅ = 5,886 N·m): calcule τ₂ em θ = ({q1}; {q2}) rad, θ̇ = ({qd1}; {qd2}) rad/s e θ̈ = ({qdd1}; {qdd2}) rad/s²."
      en: "Inverse dynamics of the lab's 2R arm (π₂ = 0.6 kg·m², π₃ = 0.32045 kg·m², π₅ = 5.886 N·m): compute τ₂ at θ = ({q1}, {q2}) rad, θ̇ = ({qd1}, {qd2}) rad/s and θ̈ = ({qdd1}, {qdd2}) rad/s²."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      qd1: {min: -2.0, max: 2.0, digits: 2}
      qd2: {min: -2.0, max: 2.0, digits: 2}
      qdd1: {min: -3.0, max: 3.0, digits: 2}
      qdd2: {min: -3.0, max: 3.0, digits: 2}
    answer:
      quantity: rnea
      q: [q1, q2]
      qd: [qd1, qd2]
      qdd: [qdd1, qdd2]
      entry: [1]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "Segunda linha de M θ̈ + C θ̇ + G: τ₂ = (π₃ + π₂ sen θ₂) θ̈₁ + π₃ θ̈₂ − π₂ cos θ₂ θ̇₁² + π₅ cos(θ₁ + θ₂)."
      en: "Second row of M θ̈ + C θ̇ + G: τ₂ = (π₃ + π₂ sin θ₂) θ̈₁ + π₃ θ̈₂ − π₂ cos θ₂ θ̇₁² + π₅ cos(θ₁ + θ₂)."
    solution:
      pt: "τ₂ = (0,32045 + 0,6 sen({q2})) · {qdd1} + 0,32045 · {qdd2} − 0,6 cos({q2}) · {qd1}² + 5,886 cos({q1} + {q2}) = {answer} N·m."
      en: "τ₂ = (0.32045 + 0.6 sin({q2})) · {qdd1} + 0.32045 · {qdd2} − 0.6 cos({q2}) · {qd1}² + 5.886 cos({q1} + {q2}) = {answer} N·m."

  - id: forward-from-rest
    text:
      pt: "Dinâmica direta do braço 2R (π₁ = 2,48772 kg·m², π₂ = 0,6 kg·m², π₃ = 0,32045 kg·m², π₄ = 24,525 N·m, π₅ = 5,886 N·m): o braço está parado em θ = ({q1}; {q2}) rad e os motores aplicam τ = ({tau1}; {tau2}) N·m. Calcule o vetor θ̈ nesse instante."
      en: "Forward dynamics of the 2R arm (π₁ = 2.48772 kg·m², π₂ = 0.6 kg·m², π₃ = 0.32045 kg·m², π₄ = 24.525 N·m, π₅ = 5.886 N·m): the arm is at rest at θ = ({q1}, {q2}) rad and the motors apply τ = ({tau1}, {tau2}) N·m. Compute the vector θ̈ at that instant."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      tau1: {min: -30.0, max: 30.0, digits: 1}
      tau2: {min: -8.0, max: 8.0, digits: 1}
    answer:
      quantity: aba
      q: [q1, q2]
      qd: [0.0, 0.0]
      tau: [tau1, tau2]
    unit: "rad/s²"
    tolerance: {rel: 2.0e-3, abs: 1.0e-3}
    hint:
      pt: "Em repouso C θ̇ = 0, então θ̈ = M⁻¹(τ − G). Com n = 2, M⁻¹ = (1/det M) [[M₂₂, −M₁₂], [−M₁₂, M₁₁]]."
      en: "At rest C θ̇ = 0, so θ̈ = M⁻¹(τ − G). With n = 2, M⁻¹ = (1/det M) [[M₂₂, −M₁₂], [−M₁₂, M₁₁]]."
    solution:
      pt: "M₁₁ = 2,48772 + 1,2 sen({q2}), M₁₂ = 0,32045 + 0,6 sen({q2}), M₂₂ = 0,32045; G = (−24,525 sen({q1}) + 5,886 cos({q1} + {q2}); 5,886 cos({q1} + {q2})); θ̈ = M⁻¹(τ − G) = {answer} rad/s²."
      en: "M₁₁ = 2.48772 + 1.2 sin({q2}), M₁₂ = 0.32045 + 0.6 sin({q2}), M₂₂ = 0.32045; G = (−24.525 sin({q1}) + 5.886 cos({q1} + {q2}), 5.886 cos({q1} + {q2})); θ̈ = M⁻¹(τ − G) = {answer} rad/s²."

  - id: computed-torque-tau1
    text:
      pt: "Um controlador de torque calculado, com o modelo exato do braço 2R, quer impor θ̈ = v = ({v1}; {v2}) rad/s² no estado θ = ({q1}; {q2}) rad, θ̇ = ({qd1}; {qd2}) rad/s. Que torque τ₁ ele manda para a junta 1?"
      en: "A computed-torque controller with the exact model of the 2R arm wants to impose θ̈ = v = ({v1}, {v2}) rad/s² at the state θ = ({q1}, {q2}) rad, θ̇ = ({qd1}, {qd2}) rad/s. What torque τ₁ does it send to joint 1?"
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      qd1: {min: -2.0, max: 2.0, digits: 2}
      qd2: {min: -2.0, max: 2.0, digits: 2}
      v1: {min: -3.0, max: 3.0, digits: 2}
      v2: {min: -3.0, max: 3.0, digits: 2}
    answer:
      quantity: rnea
      q: [q1, q2]
      qd: [qd1, qd2]
      qdd: [v1, v2]
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "τ = M(θ) v + C θ̇ + G é a dinâmica inversa com θ̈ = v. Primeira linha: τ₁ = (π₁ + 2π₂ sen θ₂) v₁ + (π₃ + π₂ sen θ₂) v₂ + π₂ cos θ₂ (2θ̇₁θ̇₂ + θ̇₂²) − π₄ sen θ₁ + π₅ cos(θ₁ + θ₂)."
      en: "τ = M(θ) v + C θ̇ + G is the inverse dynamics with θ̈ = v. First row: τ₁ = (π₁ + 2π₂ sin θ₂) v₁ + (π₃ + π₂ sin θ₂) v₂ + π₂ cos θ₂ (2θ̇₁θ̇₂ + θ̇₂²) − π₄ sin θ₁ + π₅ cos(θ₁ + θ₂)."
    solution:
      pt: "τ₁ = (2,48772 + 1,2 sen({q2})) · {v1} + (0,32045 + 0,6 sen({q2})) · {v2} + 0,6 cos({q2}) (2 · {qd1} · {qd2} + {qd2}²) − 24,525 sen({q1}) + 5,886 cos({q1} + {q2}) = {answer} N·m."
      en: "τ₁ = (2.48772 + 1.2 sin({q2})) · {v1} + (0.32045 + 0.6 sin({q2})) · {v2} + 0.6 cos({q2}) (2 · {qd1} · {qd2} + {qd2}²) − 24.525 sin({q1}) + 5.886 cos({q1} + {q2}) = {answer} N·m."

checks:
  - id: inverse-two-routes
    text:
      pt: "Dinâmica inversa do 2R: Newton–Euler recursivo = M θ̈ + C θ̇ + G montado por Lagrange."
      en: "2R inverse dynamics: recursive Newton–Euler = M θ̈ + C θ̇ + G assembled by Lagrange."
    a: {quantity: rnea, q: [0.4, -0.9], qd: [1.2, -0.5], qdd: [0.7, -1.1]}
    b: {quantity: lagrange_tau, q: [0.4, -0.9], qd: [1.2, -0.5], qdd: [0.7, -1.1], form: slides}
    tolerance: 1.0e-12
  - id: forward-two-routes
    text:
      pt: "Dinâmica direta do 2R: corpos articulados (ABA) = M⁻¹(τ − Cθ̇ − G)."
      en: "2R forward dynamics: articulated bodies (ABA) = M⁻¹(τ − Cθ̇ − G)."
    a: {quantity: aba, q: [0.4, -0.9], qd: [1.2, -0.5], tau: [2.0, -1.0]}
    b: {quantity: mass_matrix_forward, q: [0.4, -0.9], qd: [1.2, -0.5], tau: [2.0, -1.0]}
    tolerance: 1.0e-12
  - id: round-trip
    text:
      pt: "Ida e volta: a direta aplicada a τ = (−3,4914437…; 4,1712026…) N·m, o torque que a inversa dá para θ̈ = (0,7; −1,1) rad/s², devolve θ̈ = (0,7; −1,1)."
      en: "Round trip: the forward dynamics applied to τ = (−3.4914437…, 4.1712026…) N·m, the torque the inverse dynamics gives for θ̈ = (0.7, −1.1) rad/s², returns θ̈ = (0.7, −1.1)."
    a: {quantity: aba, q: [0.4, -0.9], qd: [1.2, -0.5], tau: [-3.4914437448134796, 4.171202644657337]}
    b: {value: [0.7, -1.1]}
    tolerance: 1.0e-12
  - id: inverse-two-routes-3r
    text:
      pt: "O mesmo para o braço planar 3R: Newton–Euler = Lagrange (C de Christoffel)."
      en: "The same for the planar 3R arm: Newton–Euler = Lagrange (Christoffel's C)."
    a: {quantity: rnea, robot: planar_3r, q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], qdd: [1.0, 0.5, -0.5]}
    b: {quantity: lagrange_tau, robot: planar_3r, q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], qdd: [1.0, 0.5, -0.5], form: christoffel}
    tolerance: 1.0e-12
  - id: forward-two-routes-3r
    text:
      pt: "Dinâmica direta do 3R pelos dois caminhos (θ̈ da ordem de 80 rad/s², κ(M) ≈ 116: tolerância 1e-10)."
      en: "3R forward dynamics by both routes (θ̈ of order 80 rad/s², κ(M) ≈ 116: tolerance 1e-10)."
    a: {quantity: aba, robot: planar_3r, q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], tau: [1.0, -2.0, 0.5]}
    b: {quantity: mass_matrix_forward, robot: planar_3r, q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], tau: [1.0, -2.0, 0.5]}
    tolerance: 1.0e-10
