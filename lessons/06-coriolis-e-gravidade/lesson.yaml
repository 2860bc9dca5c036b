id: 6
title: {pt: "Equação de Lagrange, C(θ, θ̇) e G(θ)", en: "Lagrange equation, C(θ, θ̇) and G(θ)"}
syllabus: 6
slides: [25, 27]
robot: planar_2r
symbolic: {robot: planar_2r, show: [C_slides, C_christoffel, G]}
lab:
  q: [0.4, -0.9]
  qd: [1.2, -0.5]
  c_form: slides
  controller: none
  gravity: true
  panels: [matrices, split]
  plots: [theta]

steps:
  - id: reference-state
    text:
      pt: "Estado de referência, simulação parada, C na forma dos slides. Confira no painel de matrizes C₁₂ = π₂cθ₂(2θ̇₁ + θ̇₂) ≈ 0,709, C₂₁ ≈ −0,354, C₂₂ = ½π₂cθ₂θ̇₁ ≈ 0,224 e o vetor Cθ̇ ≈ (−0,354; −0,537) N·m."
      en: "Reference state, simulation stopped, C in the slides' form. In the matrices panel check C₁₂ = π₂cθ₂(2θ̇₁ + θ̇₂) ≈ 0.709, C₂₁ ≈ −0.354, C₂₂ = ½π₂cθ₂θ̇₁ ≈ 0.224 and the vector Cθ̇ ≈ (−0.354, −0.537) N·m."
    setup: {q: [0.4, -0.9], qd: [1.2, -0.5], c_form: slides, controller: none, play: false}
  - id: christoffel
    text:
      pt: "Mesmo estado, C na forma de Christoffel. A matriz muda (C₁₁ = π₂cθ₂θ̇₂ ≈ −0,186 aparece, C₂₂ vai a zero), mas Cθ̇ continua igual em todos os dígitos: as duas matrizes diferem por ½(M_D − Ṁ), que anula θ̇."
      en: "Same state, C in Christoffel's form. The matrix changes (C₁₁ = π₂cθ₂θ̇₂ ≈ −0.186 appears, C₂₂ drops to zero), but Cθ̇ stays the same in every digit: the two matrices differ by ½(M_D − Ṁ), which sends θ̇ to zero."
    setup: {q: [0.4, -0.9], qd: [1.2, -0.5], c_form: christoffel, controller: none, play: false}
  - id: c-vanishes
    text:
      pt: "θ₂ = π/2: cos θ₂ = 0, então C = 0 nas duas formas mesmo com θ̇ ≠ 0. Troque a forma de C e confira. Depois aperte “Zerar θ̇” em qualquer pose: C também zera, pois é linear em θ̇."
      en: "θ₂ = π/2: cos θ₂ = 0, so C = 0 in both forms even with θ̇ ≠ 0. Switch the form of C and check. Then press “Zero θ̇” in any pose: C vanishes too, since it is linear in θ̇."
    setup: {q: [0.4, 1.5707963267948966], qd: [1.2, -0.5], c_form: slides, controller: none, play: false}
  - id: gravity-horizontal
    text:
      pt: "Pose horizontal θ = (−π/2; π/2) em repouso: G = (π₄ + π₅; π₅) ≈ (30,41; 5,89) N·m, os torques que seguram o braço parado. Desligue a gravidade na pasta Física: G vai a zero. Religue antes do próximo passo."
      en: "Horizontal pose θ = (−π/2, π/2) at rest: G = (π₄ + π₅, π₅) ≈ (30.41, 5.89) N·m, the torques that hold the arm still. Switch gravity off in the Physics folder: G drops to zero. Switch it back on before the next step."
    setup: {q: [-1.5707963267948966, 1.5707963267948966], qd: [0.0, 0.0], gravity: true, controller: none, play: false}
  - id: torque-split
    text:
      pt: "Solte o braço com τ = 0. Na decomposição do torque, M θ̈, C θ̇ e G mudam o tempo todo, mas somam zero a cada instante (o resíduo mostrado é só arredondamento)."
      en: "Let the arm go with τ = 0. In the torque split M θ̈, C θ̇ and G change all the time, yet they add up to zero at every instant (the residual shown is rounding only)."
    setup: {q: [-1.5707963267948966, 1.5707963267948966], qd: [0.0, 0.0], gravity: true, controller: none, play: true}

exercises:
  - id: cqd1
    text:
      pt: "No braço 2R do laboratório (π₂ = m₂r₂l₁ = 0,6 kg·m²), calcule a primeira componente do vetor de Coriolis e centrífugo, (Cθ̇)₁, em θ = ({q1}; {q2}) rad e θ̇ = ({qd1}; {qd2}) rad/s."
      en: "On the lab's 2R arm (π₂ = m₂r₂l₁ = 0.6 kg·m²), compute the first component of the Coriolis and centrifugal vector, (Cθ̇)₁, at θ = ({q1}, {q2}) rad and θ̇ = ({qd1}, {qd2}) rad/s."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      qd1: {min: -2.0, max: 2.0, digits: 2}
      qd2: {min: -2.0, max: 2.0, digits: 2}
    answer:
      quantity: coriolis_vector
      q: [q1, q2]
      qd: [qd1, qd2]
      form: slides
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-4}
    hint:
      pt: "Cθ̇ é o mesmo nas duas formas de C. Multiplique a primeira linha de C_slides por θ̇: (Cθ̇)₁ = π₂ cos θ₂ (2θ̇₁θ̇₂ + θ̇₂²). θ₁ não entra."
      en: "Cθ̇ is the same for both forms of C. Multiply the first row of C_slides by θ̇: (Cθ̇)₁ = π₂ cos θ₂ (2θ̇₁θ̇₂ + θ̇₂²). θ₁ does not enter."
    solution:
      pt: "(Cθ̇)₁ = 0,6 · cos({q2}) · (2 · {qd1} · {qd2} + {qd2}²) = {answer} N·m."
      en: "(Cθ̇)₁ = 0.6 · cos({q2}) · (2 · {qd1} · {qd2} + {qd2}²) = {answer} N·m."

  - id: c22-slides
    text:
      pt: "Com a massa do elo 2 trocada para m₂ = {m2} kg (r₂ = 0,4 m, l₁ = 1,0 m), calcule a entrada C₂₂ da matriz C na forma dos slides, C = M_D − ½M_Dᵀ, em θ = ({q1}; {q2}) rad e θ̇ = ({qd1}; {qd2}) rad/s. Quanto vale C₂₂ na forma de Christoffel?"
      en: "With link 2's mass changed to m₂ = {m2} kg (r₂ = 0.4 m, l₁ = 1.0 m), compute the entry C₂₂ of C in the slides' form, C = M_D − ½M_Dᵀ, at θ = ({q1}, {q2}) rad and θ̇ = ({qd1}, {qd2}) rad/s. What is C₂₂ in Christoffel's form?"
    params:
      m2: {min: 0.5, max: 3.0, digits: 2}
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      qd1: {min: -2.0, max: 2.0, digits: 2}
      qd2: {min: -2.0, max: 2.0, digits: 2}
    answer:
      quantity: coriolis_matrix
      q: [q1, q2]
      qd: [qd1, qd2]
      form: slides
      edits: {link2: {mass: m2}}
      entry: [1, 1]
    unit: "kg·m²/s"
    tolerance: {rel: 1.0e-3, abs: 1.0e-5}
    hint:
      pt: "M_D = [M₁θ̇  M₂θ̇] com M₁ = 0 e M₂ = π₂cθ₂ [[2, 1], [1, 0]], π₂ = m₂r₂l₁. A entrada (2,2) de M_D − ½M_Dᵀ é ½(M_D)₂₂."
      en: "M_D = [M₁θ̇  M₂θ̇] with M₁ = 0 and M₂ = π₂cθ₂ [[2, 1], [1, 0]], π₂ = m₂r₂l₁. The (2,2) entry of M_D − ½M_Dᵀ is ½(M_D)₂₂."
    solution:
      pt: "π₂ = {m2} · 0,4 · 1,0; (M_D)₂₂ = π₂ cos θ₂ θ̇₁, então C₂₂ = ½ π₂ cos({q2}) · {qd1} = {answer} kg·m²/s. Na forma de Christoffel C₂₂ = 0: as duas matrizes são diferentes, mas dão o mesmo Cθ̇."
      en: "π₂ = {m2} · 0.4 · 1.0; (M_D)₂₂ = π₂ cos θ₂ θ̇₁, so C₂₂ = ½ π₂ cos({q2}) · {qd1} = {answer} kg·m²/s. In Christoffel's form C₂₂ = 0: the two matrices differ, yet give the same Cθ̇."

  - id: g1
    text:
      pt: "Com a massa do elo 1 trocada para m₁ = {m1} kg (r₁ = 0,5 m; m₂ = 1,5 kg, l₁ = 1,0 m, r₂ = 0,4 m; g = 9,81 m/s²), calcule o torque de gravidade G₁ na junta 1 em θ = ({q1}; {q2}) rad."
      en: "With link 1's mass changed to m₁ = {m1} kg (r₁ = 0.5 m; m₂ = 1.5 kg, l₁ = 1.0 m, r₂ = 0.4 m; g = 9.81 m/s²), compute the gravity torque G₁ on joint 1 at θ = ({q1}, {q2}) rad."
    params:
      m1: {min: 0.5, max: 4.0, digits: 2}
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
    answer:
      quantity: gravity_vector
      q: [q1, q2]
      edits: {link1: {mass: m1}}
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "G = ∇g com g(θ) = π₄ cos θ₁ + π₅ sen(θ₁ + θ₂): G₁ = −π₄ sen θ₁ + π₅ cos(θ₁ + θ₂), π₄ = (m₁r₁ + m₂l₁)g, π₅ = m₂r₂g."
      en: "G = ∇g with g(θ) = π₄ cos θ₁ + π₅ sin(θ₁ + θ₂): G₁ = −π₄ sin θ₁ + π₅ cos(θ₁ + θ₂), π₄ = (m₁r₁ + m₂l₁)g, π₅ = m₂r₂g."
    solution:
      pt: "π₄ = ({m1} · 0,5 + 1,5 · 1,0) · 9,81 e π₅ = 1,5 · 0,4 · 9,81 = 5,886 N·m; G₁ = −π₄ sen({q1}) + 5,886 cos({q1} + {q2}) = {answer} N·m."
      en: "π₄ = ({m1} · 0.5 + 1.5 · 1.0) · 9.81 and π₅ = 1.5 · 0.4 · 9.81 = 5.886 N·m; G₁ = −π₄ sin({q1}) + 5.886 cos({q1} + {q2}) = {answer} N·m."

checks:
  - id: c-closed-form
    text:
      pt: "C na forma dos slides: o motor geral (derivadas de M) contra a forma fechada do 2R (SYLLABUS §10)."
      en: "C in the slides' form: the general engine (derivatives of M) against the 2R closed form (SYLLABUS §10)."
    a: {quantity: coriolis_matrix, q: [0.4, -0.9], qd: [1.2, -0.5], form: slides}
    b: {quantity: closed.planar_2r.C, q: [0.4, -0.9], qd: [1.2, -0.5]}
    tolerance: 1.0e-12
  - id: cqd-two-forms
    text:
      pt: "Cθ̇ é único: a forma dos slides e a de Christoffel dão o mesmo vetor."
      en: "Cθ̇ is unique: the slides' form and Christoffel's give the same vector."
    a: {quantity: coriolis_vector, q: [0.4, -0.9], qd: [1.2, -0.5], form: slides}
    b: {quantity: coriolis_vector, q: [0.4, -0.9], qd: [1.2, -0.5], form: christoffel}
    tolerance: 1.0e-12
  - id: velocity-and-gravity-terms
    text:
      pt: "Com θ̈ = 0 sobra Cθ̇ + G: Newton–Euler recursivo contra a soma de Lagrange."
      en: "With θ̈ = 0 what is left is Cθ̇ + G: recursive Newton–Euler against the Lagrange sum."
    a: {quantity: rnea, q: [0.4, -0.9], qd: [1.2, -0.5], qdd: [0.0, 0.0]}
    b: {quantity: lagrange_tau, q: [0.4, -0.9], qd: [1.2, -0.5], qdd: [0.0, 0.0], form: christoffel}
    tolerance: 1.0e-12
  - id: g-closed-form
    text:
      pt: "G = ∇g: o motor geral contra G = (−π₄ sen θ₁ + π₅ cos(θ₁+θ₂); π₅ cos(θ₁+θ₂))."
      en: "G = ∇g: the general engine against G = (−π₄ sin θ₁ + π₅ cos(θ₁+θ₂), π₅ cos(θ₁+θ₂))."
    a: {quantity: gravity_vector, q: [0.4, -0.9]}
    b: {quantity: closed.planar_2r.G, q: [0.4, -0.9]}
    tolerance: 1.0e-12
  - id: christoffel-symbolic
    text:
      pt: "C de Christoffel: a derivação simbólica (sympy) contra o motor numérico."
      en: "Christoffel's C: the symbolic derivation (sympy) against the numeric engine."
    a: {quantity: symbolic.C, q: [0.4, -0.9], qd: [1.2, -0.5], form: christoffel}
    b: {quantity: coriolis_matrix, q: [0.4, -0.9], qd: [1.2, -0.5], form: christoffel}
    tolerance: 1.0e-12
  - id: pp-c-zero
    text:
      pt: "Braço PP: M constante, logo C = 0 (motor geral contra a forma fechada)."
      en: "PP arm: M is constant, so C = 0 (general engine against the closed form)."
    a: {quantity: coriolis_matrix, robot: planar_pp, q: [0.5, 0.3], qd: [0.4, -0.2], form: slides}
    b: {quantity: closed.planar_pp.C, robot: planar_pp, q: [0.5, 0.3]}
    tolerance: 1.0e-12
