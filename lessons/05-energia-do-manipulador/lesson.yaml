id: 5
title: {pt: "Energia do manipulador e a matriz de massa M(θ)", en: "Manipulator energy and the mass matrix M(θ)"}
syllabus: 5
slides: [21, 25]
robot: planar_2r
symbolic: {robot: planar_2r, show: [K, P, M]}
lab:
  q: [0.0, 0.0]
  qd: [0.0, 0.0]
  c_form: slides
  controller: none
  gravity: true
  friction: false
  panels: [matrices, editor, plots]
  plots: [energy]
steps:
  - id: quem-muda-m
    text:
      pt: "Em θ = (0, 0), M = [[2,488; 0,320]; [0,320; 0,320]] kg·m². Mova o slider de θ₁: M não muda. Mova o de θ₂: M₁₁ = π₁ + 2π₂ sen θ₂ e M₁₂ = π₃ + π₂ sen θ₂ variam; M₂₂ = π₃ fica fixo."
      en: "At θ = (0, 0), M = [[2.488, 0.320], [0.320, 0.320]] kg·m². Move the θ₁ slider: M does not change. Move the θ₂ one: M₁₁ = π₁ + 2π₂ sin θ₂ and M₁₂ = π₃ + π₂ sin θ₂ vary; M₂₂ = π₃ stays fixed."
    setup: {q: [0.0, 0.0], qd: [0.0, 0.0], controller: none}
  - id: extremos
    text:
      pt: "Em θ₂ = π/2, M₁₁ = π₁ + 2π₂ ≈ 3,688 kg·m² (o máximo); leve θ₂ a −π/2 e M₁₁ ≈ 1,288 kg·m² (o mínimo). Os autovalores de M continuam positivos em toda pose."
      en: "At θ₂ = π/2, M₁₁ = π₁ + 2π₂ ≈ 3.688 kg·m² (the maximum); take θ₂ to −π/2 and M₁₁ ≈ 1.288 kg·m² (the minimum). M's eigenvalues stay positive in every pose."
    setup: {q: [0.0, 1.5707963267948966], qd: [0.0, 0.0], controller: none}
  - id: sem-acoplamento
    text:
      pt: "No Editor de inércia, elo link2, ponha r_c = (0, 0, 0) e aplique: C₂ fica sobre o eixo da junta 2, π₂ = m₂ r₂ l₁ = 0 e M = [[2,248; 0,080]; [0,080; 0,080]] em qualquer pose. Restaure o elo depois."
      en: "In the Inertia editor, link link2, set r_c = (0, 0, 0) and apply: C₂ sits on joint 2's axis, π₂ = m₂ r₂ l₁ = 0 and M = [[2.248, 0.080], [0.080, 0.080]] in every pose. Reset the link afterwards."
    setup: {q: [0.3, -0.7], qd: [0.0, 0.0], controller: none}
  - id: k-a-partir-de-m
    text:
      pt: "Sem gravidade, de θ = (0, 0) com θ̇ = (1, 0) rad/s: K = ½ θ̇ᵀ M θ̇ = ½ M₁₁ ≈ 1,244 J. Rodando sem torque, M(θ) muda, θ̇ se ajusta e K fica constante no gráfico Energia."
      en: "Without gravity, from θ = (0, 0) with θ̇ = (1, 0) rad/s: K = ½ θ̇ᵀ M θ̇ = ½ M₁₁ ≈ 1.244 J. Running with no torque, M(θ) changes, θ̇ adjusts and K stays constant in the Energy plot."
    setup: {q: [0.0, 0.0], qd: [1.0, 0.0], controller: none, gravity: false, play: true}
  - id: energia-com-gravidade
    text:
      pt: "Com gravidade, solte de θ = (0,5; −0,3): P = π₄ cos θ₁ + π₅ sen(θ₁ + θ₂) e K trocam energia e E = K + P fica constante (a deriva mede só o erro do integrador)."
      en: "With gravity, release from θ = (0.5, −0.3): P = π₄ cos θ₁ + π₅ sin(θ₁ + θ₂) and K trade energy and E = K + P stays constant (the drift measures only the integrator's error)."
    setup: {q: [0.5, -0.3], qd: [0.0, 0.0], controller: none, gravity: true, play: true}
exercises:
  - id: m11
    text:
      pt: "No braço 2R da aula, troque a massa do elo 2 para m₂ = {m2} kg (mesmo r₂ = 0,4 m e mesmo I^c_2zz = 0,08045 kg·m²). Calcule M₁₁ em θ = (0, {q2}) rad."
      en: "On the lesson's 2R arm, change link 2's mass to m₂ = {m2} kg (same r₂ = 0.4 m and same I^c_2zz = 0.08045 kg·m²). Compute M₁₁ at θ = (0, {q2}) rad."
    params:
      m2: {min: 0.5, max: 3.0, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
    answer:
      quantity: mass_matrix
      q: [0.0, q2]
      edits: {link2: {mass: m2}}
      entry: [0, 0]
    unit: "kg·m²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "M₁₁ = π₁ + 2π₂ sen θ₂, com π₁ = I^c_1zz + m₁r₁² + I^c_2zz + m₂r₂² + m₂l₁² e π₂ = m₂r₂l₁ (I^c_1zz = 0,16727 kg·m², m₁ = 2 kg, r₁ = 0,5 m, l₁ = 1 m)."
      en: "M₁₁ = π₁ + 2π₂ sin θ₂, with π₁ = I^c_1zz + m₁r₁² + I^c_2zz + m₂r₂² + m₂l₁² and π₂ = m₂r₂l₁ (I^c_1zz = 0.16727 kg·m², m₁ = 2 kg, r₁ = 0.5 m, l₁ = 1 m)."
    solution:
      pt: "π₁ = 0,16727 + 0,5 + 0,08045 + {m2} · (0,16 + 1) e π₂ = 0,4 · {m2}; M₁₁ = π₁ + 2π₂ sen({q2}) = {answer} kg·m²."
      en: "π₁ = 0.16727 + 0.5 + 0.08045 + {m2} · (0.16 + 1) and π₂ = 0.4 · {m2}; M₁₁ = π₁ + 2π₂ sin({q2}) = {answer} kg·m²."
  - id: energia-cinetica
    text:
      pt: "No braço 2R da aula, calcule a energia cinética em θ = ({q1}, {q2}) rad com θ̇ = ({w1}, {w2}) rad/s."
      en: "On the lesson's 2R arm, compute the kinetic energy at θ = ({q1}, {q2}) rad with θ̇ = ({w1}, {w2}) rad/s."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      w1: {min: -2.0, max: 2.0, digits: 2}
      w2: {min: -2.0, max: 2.0, digits: 2}
    answer:
      quantity: kinetic_energy_matrix
      q: [q1, q2]
      qd: [w1, w2]
    unit: "J"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "K = ½ θ̇ᵀ M(θ) θ̇ = ½ (M₁₁ θ̇₁² + 2 M₁₂ θ̇₁ θ̇₂ + M₂₂ θ̇₂²), com π₁ ≈ 2,48772, π₂ = 0,6, π₃ = 0,32045 kg·m²."
      en: "K = ½ θ̇ᵀ M(θ) θ̇ = ½ (M₁₁ θ̇₁² + 2 M₁₂ θ̇₁ θ̇₂ + M₂₂ θ̇₂²), with π₁ ≈ 2.48772, π₂ = 0.6, π₃ = 0.32045 kg·m²."
    solution:
      pt: "M₁₁ = 2,48772 + 1,2 sen({q2}), M₁₂ = 0,32045 + 0,6 sen({q2}), M₂₂ = 0,32045; K = ½ (M₁₁ · {w1}² + 2 M₁₂ · {w1} · {w2} + M₂₂ · {w2}²) = {answer} J (θ₁ não entra)."
      en: "M₁₁ = 2.48772 + 1.2 sin({q2}), M₁₂ = 0.32045 + 0.6 sin({q2}), M₂₂ = 0.32045; K = ½ (M₁₁ · {w1}² + 2 M₁₂ · {w1} · {w2} + M₂₂ · {w2}²) = {answer} J (θ₁ does not enter)."
  - id: energia-potencial
    text:
      pt: "No braço 2R da aula (g = 9,81 m/s², x₀ para cima), calcule a energia potencial P = g(θ) em θ = ({q1}, {q2}) rad."
      en: "On the lesson's 2R arm (g = 9.81 m/s², x₀ pointing up), compute the potential energy P = g(θ) at θ = ({q1}, {q2}) rad."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
    answer:
      quantity: potential_energy
      q: [q1, q2]
    unit: "J"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "P = −Σ m_i gᵀ p^c_0i; a altura de C₁ é r₁ cos θ₁ e a de C₂ é l₁ cos θ₁ + r₂ sen(θ₁ + θ₂), porque r_c2 = −r₂ y₂. Logo P = π₄ cos θ₁ + π₅ sen(θ₁ + θ₂) com π₄ = m₁r₁g + m₂l₁g."
      en: "P = −Σ m_i gᵀ p^c_0i; the height of C₁ is r₁ cos θ₁ and that of C₂ is l₁ cos θ₁ + r₂ sin(θ₁ + θ₂), because r_c2 = −r₂ y₂. So P = π₄ cos θ₁ + π₅ sin(θ₁ + θ₂) with π₄ = m₁r₁g + m₂l₁g."
    solution:
      pt: "π₄ = (2 · 0,5 + 1,5 · 1) · 9,81 = 24,525 J e π₅ = 1,5 · 0,4 · 9,81 = 5,886 J; P = 24,525 cos({q1}) + 5,886 sen({q1} + {q2}) = {answer} J."
      en: "π₄ = (2 · 0.5 + 1.5 · 1) · 9.81 = 24.525 J and π₅ = 1.5 · 0.4 · 9.81 = 5.886 J; P = 24.525 cos({q1}) + 5.886 sin({q1} + {q2}) = {answer} J."
  - id: pp-energia-cinetica
    text:
      pt: "No braço cartesiano PP (m₁ = 3 kg, m₂ = 1,5 kg), a junta 1 anda a ḋ₁ = {v1} m/s e a junta 2 a ḋ₂ = {v2} m/s. Calcule K."
      en: "On the cartesian PP arm (m₁ = 3 kg, m₂ = 1.5 kg), joint 1 moves at ḋ₁ = {v1} m/s and joint 2 at ḋ₂ = {v2} m/s. Compute K."
    params:
      v1: {min: -1.0, max: 1.0, digits: 2}
      v2: {min: -1.0, max: 1.0, digits: 2}
    answer:
      quantity: kinetic_energy
      robot: planar_pp
      q: [0.5, 0.3]
      qd: [v1, v2]
    unit: "J"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "Colunas prismáticas [h_k; 0] e z₀ ⊥ z₁ dão M = diag(m₁ + m₂, m₂), constante."
      en: "Prismatic columns [h_k; 0] and z₀ ⊥ z₁ give M = diag(m₁ + m₂, m₂), constant."
    solution:
      pt: "K = ½ (m₁ + m₂) ḋ₁² + ½ m₂ ḋ₂² = ½ · 4,5 · {v1}² + ½ · 1,5 · {v2}² = {answer} J."
      en: "K = ½ (m₁ + m₂) ḋ₁² + ½ m₂ ḋ₂² = ½ · 4.5 · {v1}² + ½ · 1.5 · {v2}² = {answer} J."
checks:
  - id: k-elos-vs-matriz
    text:
      pt: "K somado elo a elo (½ m v_c² + ½ ωᵀ I_c ω) = ½ θ̇ᵀ M(θ) θ̇ com M = Σ J_iᵀ M̄_i J_i, no braço 2R."
      en: "K summed link by link (½ m v_c² + ½ ωᵀ I_c ω) = ½ θ̇ᵀ M(θ) θ̇ with M = Σ J_iᵀ M̄_i J_i, on the 2R arm."
    a: {quantity: kinetic_energy, q: [0.3, -0.7], qd: [1.2, -0.5]}
    b: {quantity: kinetic_energy_matrix, q: [0.3, -0.7], qd: [1.2, -0.5]}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: m-forma-fechada-2r
    text:
      pt: "M(θ) do motor = a forma fechada [[π₁ + 2π₂ sθ₂, π₃ + π₂ sθ₂], [π₃ + π₂ sθ₂, π₃]] dos slides."
      en: "The engine's M(θ) = the slides' closed form [[π₁ + 2π₂ sθ₂, π₃ + π₂ sθ₂], [π₃ + π₂ sθ₂, π₃]]."
    a: {quantity: mass_matrix, q: [0.3, -0.7]}
    b: {quantity: closed.planar_2r.M, q: [0.3, -0.7]}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: m-simbolica-2r
    text:
      pt: "M(θ) do motor numérico = M(θ) derivada simbolicamente (sympy) e avaliada no mesmo estado."
      en: "The numerical engine's M(θ) = M(θ) derived symbolically (sympy) and evaluated at the same state."
    a: {quantity: mass_matrix, q: [1.1, 0.4]}
    b: {quantity: symbolic.M, q: [1.1, 0.4]}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: g-gradiente-2r
    text:
      pt: "G(θ) do motor = ∇g(θ) da energia potencial P = π₄ cos θ₁ + π₅ sen(θ₁ + θ₂), isto é [−π₄ sθ₁ + π₅ c(θ₁+θ₂), π₅ c(θ₁+θ₂)], com π₄ = m₁r₁g + m₂l₁g."
      en: "The engine's G(θ) = ∇g(θ) of the potential energy P = π₄ cos θ₁ + π₅ sin(θ₁ + θ₂), that is [−π₄ sθ₁ + π₅ c(θ₁+θ₂), π₅ c(θ₁+θ₂)], with π₄ = m₁r₁g + m₂l₁g."
    a: {quantity: gravity_vector, q: [0.3, -0.7]}
    b: {quantity: closed.planar_2r.G, q: [0.3, -0.7]}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: m-constante-sem-acoplamento
    text:
      pt: "Com C₂ sobre o eixo da junta 2 (r_c2 = 0, logo π₂ = 0), M não depende de θ: M em θ = (0,3; −0,7) = M em θ = (−1,2; 1,3)."
      en: "With C₂ on joint 2's axis (r_c2 = 0, so π₂ = 0), M does not depend on θ: M at θ = (0.3, −0.7) = M at θ = (−1.2, 1.3)."
    a: {quantity: mass_matrix, q: [0.3, -0.7], edits: {link2: {com: [0.0, 0.0, 0.0]}}}
    b: {quantity: mass_matrix, q: [-1.2, 1.3], edits: {link2: {com: [0.0, 0.0, 0.0]}}}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: m-forma-fechada-pp
    text:
      pt: "No braço PP, M(θ) do motor = diag(m₁ + m₂, m₂) em qualquer posição."
      en: "On the PP arm, the engine's M(θ) = diag(m₁ + m₂, m₂) at any position."
    a: {quantity: mass_matrix, robot: planar_pp, q: [0.4, 0.2]}
    b: {quantity: closed.planar_pp.M, robot: planar_pp, q: [0.4, 0.2]}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: k-elos-vs-matriz-pp
    text:
      pt: "No braço PP, K elo a elo = ½ θ̇ᵀ M θ̇ (colunas prismáticas [h_k; 0])."
      en: "On the PP arm, K link by link = ½ θ̇ᵀ M θ̇ (prismatic columns [h_k; 0])."
    a: {quantity: kinetic_energy, robot: planar_pp, q: [0.4, 0.2], qd: [0.3, -0.6]}
    b: {quantity: kinetic_energy_matrix, robot: planar_pp, q: [0.4, 0.2], qd: [0.3, -0.6]}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
