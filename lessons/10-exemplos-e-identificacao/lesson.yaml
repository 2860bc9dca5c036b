id: 10
title: {pt: "Exemplos resolvidos e identificação de parâmetros", en: "Worked examples and parameter identification"}
syllabus: 10
slides: [35, 44]
robot: planar_2r
symbolic: {robot: planar_pp, show: [M, C_slides, G]}
lab:
  q: [0.0, 0.0]
  qd: [0.0, 0.0]
  c_form: slides
  controller: none
  gravity: true
  panels: [matrices, editor]
  plots: [theta]

steps:
  - id: zero-pose
    text:
      pt: "θ = 0: o elo 1 aponta para cima e o elo 2 sai na horizontal. Confira M = [[π₁, π₃], [π₃, π₃]] ≈ [[2,4877; 0,3205], [0,3205; 0,3205]] kg·m² e G = (π₅; π₅) ≈ (5,886; 5,886) N·m: só o peso do elo 2 faz torque."
      en: "θ = 0: link 1 points up and link 2 sticks out horizontally. Check M = [[π₁, π₃], [π₃, π₃]] ≈ [[2.4877, 0.3205], [0.3205, 0.3205]] kg·m² and G = (π₅, π₅) ≈ (5.886, 5.886) N·m: only link 2's weight makes a torque."
    setup: {q: [0.0, 0.0], qd: [0.0, 0.0], c_form: slides, controller: none, play: false}
  - id: horizontal-pose
    text:
      pt: "Pose horizontal θ = (−π/2; π/2), sen θ₂ = 1: M₁₁ = π₁ + 2π₂ ≈ 3,688, M₁₂ = π₃ + π₂ ≈ 0,921 kg·m² e G = (π₄ + π₅; π₅) ≈ (30,41; 5,886) N·m. Aqui π₄ = m₁r₁g + m₂l₁g = 24,525 N·m; com o π₄ impresso nos slides (m₂r₁g + m₂l₁g) G₁ sairia 2,45 N·m menor."
      en: "Horizontal pose θ = (−π/2, π/2), sin θ₂ = 1: M₁₁ = π₁ + 2π₂ ≈ 3.688, M₁₂ = π₃ + π₂ ≈ 0.921 kg·m² and G = (π₄ + π₅, π₅) ≈ (30.41, 5.886) N·m. Here π₄ = m₁r₁g + m₂l₁g = 24.525 N·m; with the π₄ printed in the slides (m₂r₁g + m₂l₁g) G₁ would come out 2.45 N·m lower."
    setup: {q: [-1.5707963267948966, 1.5707963267948966], qd: [0.0, 0.0], c_form: slides, controller: none, play: false}
  - id: coriolis-closed-form
    text:
      pt: "θ = (0,4; −0,9) rad, θ̇ = (1,2; −0,5) rad/s, C na forma dos slides: confira C₁₂ = π₂cθ₂(2θ̇₁ + θ̇₂) ≈ 0,709, C₂₁ = −½π₂cθ₂(2θ̇₁ + θ̇₂) ≈ −0,354 e C₂₂ = ½π₂cθ₂θ̇₁ ≈ 0,224 kg·m²/s."
      en: "θ = (0.4, −0.9) rad, θ̇ = (1.2, −0.5) rad/s, C in the slides' form: check C₁₂ = π₂cθ₂(2θ̇₁ + θ̇₂) ≈ 0.709, C₂₁ = −½π₂cθ₂(2θ̇₁ + θ̇₂) ≈ −0.354 and C₂₂ = ½π₂cθ₂θ̇₁ ≈ 0.224 kg·m²/s."
    setup: {q: [0.4, -0.9], qd: [1.2, -0.5], c_form: slides, controller: none, play: false}
  - id: edit-link2-mass
    text:
      pt: "De volta a θ = 0. No editor de inércia, escolha o elo link2 e mude a massa para 3 kg (o tensor I_c é mantido). Recalcule à mão π₁ ≈ 4,2277, π₃ = 0,56045 e π₅ = 11,772, e confira M₁₁ ≈ 4,2277, M₁₂ = M₂₂ ≈ 0,5605 e G = (11,772; 11,772). Depois “Restaurar todos os elos”."
      en: "Back to θ = 0. In the inertia editor, pick link link2 and change its mass to 3 kg (the tensor I_c is kept). Recompute by hand π₁ ≈ 4.2277, π₃ = 0.56045 and π₅ = 11.772, and check M₁₁ ≈ 4.2277, M₁₂ = M₂₂ ≈ 0.5605 and G = (11.772, 11.772). Then “Reset all links”."
    setup: {q: [0.0, 0.0], qd: [0.0, 0.0], c_form: slides, controller: none, play: false}

exercises:
  - id: pi4-corrected
    text:
      pt: "No braço 2R, troque as massas para m₁ = {m1} kg e m₂ = {m2} kg (r₁ = 0,5 m, l₁ = 1,0 m, g = 9,81 m/s²). Calcule π₄, que é também o torque de gravidade G₁ em θ = (−π/2; 0), com o elo 1 na horizontal e cos(θ₁ + θ₂) = 0. Use a forma corrigida, não a dos slides."
      en: "On the 2R arm, change the masses to m₁ = {m1} kg and m₂ = {m2} kg (r₁ = 0.5 m, l₁ = 1.0 m, g = 9.81 m/s²). Compute π₄, which is also the gravity torque G₁ at θ = (−π/2, 0), with link 1 horizontal and cos(θ₁ + θ₂) = 0. Use the corrected form, not the slides'."
    params:
      m1: {min: 0.5, max: 4.0, digits: 2}
      m2: {min: 0.5, max: 3.0, digits: 2}
    answer:
      quantity: gravity_vector
      q: [-1.5707963267948966, 0.0]
      edits: {link1: {mass: m1}, link2: {mass: m2}}
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "π₄ = m₁r₁g + m₂l₁g: o elo 1 contribui com a sua massa no seu centro de massa (r₁) e o elo 2 com a sua massa na junta 2 (l₁). Os slides imprimem m₂r₁g, o que está errado."
      en: "π₄ = m₁r₁g + m₂l₁g: link 1 contributes its own mass at its centre of mass (r₁) and link 2 its mass at joint 2 (l₁). The slides print m₂r₁g, which is wrong."
    solution:
      pt: "π₄ = ({m1} · 0,5 + {m2} · 1,0) · 9,81 = {answer} N·m."
      en: "π₄ = ({m1} · 0.5 + {m2} · 1.0) · 9.81 = {answer} N·m."

  - id: pp-gravity
    text:
      pt: "Braço cartesiano PP (robô planar_pp) com massas m₁ = {m1} kg e m₂ = {m2} kg, g = 9,81 m/s². Que força a junta 1 (vertical) precisa fazer para segurar o braço parado?"
      en: "Cartesian PP arm (robot planar_pp) with masses m₁ = {m1} kg and m₂ = {m2} kg, g = 9.81 m/s². What force must joint 1 (vertical) exert to hold the arm still?"
    params:
      m1: {min: 1.0, max: 6.0, digits: 2}
      m2: {min: 0.5, max: 3.0, digits: 2}
    answer:
      robot: planar_pp
      quantity: gravity_vector
      q: [0.5, 0.3]
      edits: {link1: {mass: m1}, link2: {mass: m2}}
      entry: [0]
    unit: "N"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "g(θ) = (m₁ + m₂) g d₁, logo G = ∇g = [(m₁ + m₂) g, 0]ᵀ: a junta 1 levanta os dois elos, a junta 2 é horizontal."
      en: "g(θ) = (m₁ + m₂) g d₁, so G = ∇g = [(m₁ + m₂) g, 0]ᵀ: joint 1 lifts both links, joint 2 is horizontal."
    solution:
      pt: "G₁ = ({m1} + {m2}) · 9,81 = {answer} N; G₂ = 0."
      en: "G₁ = ({m1} + {m2}) · 9.81 = {answer} N; G₂ = 0."

  - id: m11-with-m2
    text:
      pt: "No braço 2R, a massa do elo 2 passa a m₂ = {m2} kg (I^c_2zz = 0,08045 kg·m² mantido, r₂ = 0,4 m, l₁ = 1,0 m; elo 1: I^c_1zz = 0,167267 kg·m², m₁ = 2 kg, r₁ = 0,5 m). Calcule M₁₁ em θ₂ = {q2} rad."
      en: "On the 2R arm, link 2's mass becomes m₂ = {m2} kg (I^c_2zz = 0.08045 kg·m² kept, r₂ = 0.4 m, l₁ = 1.0 m; link 1: I^c_1zz = 0.167267 kg·m², m₁ = 2 kg, r₁ = 0.5 m). Compute M₁₁ at θ₂ = {q2} rad."
    params:
      m2: {min: 0.5, max: 3.0, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
    answer:
      quantity: mass_matrix
      q: [0.0, q2]
      edits: {link2: {mass: m2}}
      entry: [0, 0]
    unit: "kg·m²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-5}
    hint:
      pt: "M₁₁ = π₁ + 2π₂ sen θ₂, com π₁ = I^c_1zz + m₁r₁² + I^c_2zz + m₂r₂² + m₂l₁² e π₂ = m₂r₂l₁. θ₁ não entra."
      en: "M₁₁ = π₁ + 2π₂ sin θ₂, with π₁ = I^c_1zz + m₁r₁² + I^c_2zz + m₂r₂² + m₂l₁² and π₂ = m₂r₂l₁. θ₁ does not enter."
    solution:
      pt: "π₁ = 0,167267 + 2 · 0,25 + 0,08045 + {m2} · (0,16 + 1,0), π₂ = 0,4 · {m2}; M₁₁ = π₁ + 2π₂ sen({q2}) = {answer} kg·m²."
      en: "π₁ = 0.167267 + 2 · 0.25 + 0.08045 + {m2} · (0.16 + 1.0), π₂ = 0.4 · {m2}; M₁₁ = π₁ + 2π₂ sin({q2}) = {answer} kg·m²."

checks:
  - id: pp-mass-matrix
    text:
      pt: "Braço PP: M do motor geral = diag(m₁ + m₂, m₂)."
      en: "PP arm: the general engine's M = diag(m₁ + m₂, m₂)."
    a: {quantity: mass_matrix, robot: planar_pp, q: [0.5, 0.3]}
    b: {quantity: closed.planar_pp.M, robot: planar_pp, q: [0.5, 0.3]}
    tolerance: 1.0e-12
  - id: pp-gravity
    text:
      pt: "Braço PP: G do motor geral = [(m₁ + m₂) g, 0]."
      en: "PP arm: the general engine's G = [(m₁ + m₂) g, 0]."
    a: {quantity: gravity_vector, robot: planar_pp, q: [0.5, 0.3]}
    b: {quantity: closed.planar_pp.G, robot: planar_pp, q: [0.5, 0.3]}
    tolerance: 1.0e-12
  - id: 2r-mass-matrix
    text:
      pt: "Braço 2R: M do motor geral (Σ J_iᵀ M̄_i J_i) = forma fechada em π₁, π₂, π₃."
      en: "2R arm: the general engine's M (Σ J_iᵀ M̄_i J_i) = closed form in π₁, π₂, π₃."
    a: {quantity: mass_matrix, q: [1.1, 0.7]}
    b: {quantity: closed.planar_2r.M, q: [1.1, 0.7]}
    tolerance: 1.0e-12
  - id: 2r-coriolis
    text:
      pt: "Braço 2R: C (forma dos slides) do motor geral = forma fechada."
      en: "2R arm: the general engine's C (slides' form) = closed form."
    a: {quantity: coriolis_matrix, q: [1.1, 0.7], qd: [-0.8, 1.9], form: slides}
    b: {quantity: closed.planar_2r.C, q: [1.1, 0.7], qd: [-0.8, 1.9]}
    tolerance: 1.0e-12
  - id: 2r-gravity
    text:
      pt: "Braço 2R: G do motor geral = forma fechada com π₄ = m₁r₁g + m₂l₁g corrigido."
      en: "2R arm: the general engine's G = closed form with the corrected π₄ = m₁r₁g + m₂l₁g."
    a: {quantity: gravity_vector, q: [1.1, 0.7]}
    b: {quantity: closed.planar_2r.G, q: [1.1, 0.7]}
    tolerance: 1.0e-12
  - id: 2r-parameters
    text:
      pt: "Os π calculados do modelo = os valores à mão com os dados do URDF: (2,4877167; 0,6; 0,32045; 24,525; 5,886). π₄ confirma a correção (os slides dariam 22,0725)."
      en: "The π's computed from the model = the hand values from the URDF data: (2.4877167, 0.6, 0.32045, 24.525, 5.886). π₄ confirms the correction (the slides would give 22.0725)."
    a: {quantity: closed.planar_2r.pi}
    b: {value: [2.4877166666666667, 0.6, 0.32045, 24.525, 5.886]}
    tolerance: 1.0e-12
  - id: 2r-regressor-vs-newton-euler
    text:
      pt: "Y Π com as linhas da aula (colunas de gravidade −sθ₁ e c(θ₁+θ₂)) = τ por Newton–Euler recursivo."
      en: "Y Π with the lesson's rows (gravity columns −sθ₁ and c(θ₁+θ₂)) = τ by recursive Newton–Euler."
    a: {quantity: closed.planar_2r.regressor_tau, q: [1.1, 0.7], qd: [-0.8, 1.9], qdd: [0.6, -1.4]}
    b: {quantity: rnea, q: [1.1, 0.7], qd: [-0.8, 1.9], qdd: [0.6, -1.4]}
    tolerance: 1.0e-12
  - id: general-regressor-vs-newton-euler
    text:
      pt: "O regressor geral (10 parâmetros inerciais por elo) também reproduz τ."
      en: "The general regressor (10 inertial parameters per link) reproduces τ as well."
    a: {quantity: regressor_tau, q: [1.1, 0.7], qd: [-0.8, 1.9], qdd: [0.6, -1.4]}
    b: {quantity: rnea, q: [1.1, 0.7], qd: [-0.8, 1.9], qdd: [0.6, -1.4]}
    tolerance: 1.0e-12
  - id: symbolic-mass-matrix
    text:
      pt: "A derivação simbólica (sympy) de M, avaliada no estado, = o motor numérico."
      en: "The symbolic derivation (sympy) of M, evaluated at the state, = the numeric engine."
    a: {quantity: symbolic.M, q: [1.1, 0.7]}
    b: {quantity: mass_matrix, q: [1.1, 0.7]}
    tolerance: 1.0e-12
  - id: symbolic-gravity
    text:
      pt: "A derivação simbólica de G = ∇g, avaliada no estado, = o motor numérico."
      en: "The symbolic derivation of G = ∇g, evaluated at the state, = the numeric engine."
    a: {quantity: symbolic.G, q: [1.1, 0.7]}
    b: {quantity: gravity_vector, q: [1.1, 0.7]}
    tolerance: 1.0e-12
  - id: identify-noise-free
    text:
      pt: "Mínimos quadrados Π̂ = (𝒴ᵀ𝒴)⁻¹𝒴ᵀT sobre uma excitação simulada sem ruído recuperam Π."
      en: "Least squares Π̂ = (𝒴ᵀ𝒴)⁻¹𝒴ᵀT on a noise-free simulated excitation recovers Π."
    a: {quantity: identify.planar_2r, noise: 0.0, duration: 10.0, seed: 7}
    b: {quantity: closed.planar_2r.pi}
    tolerance: 1.0e-8
