id: 12
title: {pt: "Operadores espaciais: de Newton–Euler a Lagrange", en: "Spatial operators: from Newton–Euler to Lagrange"}
syllabus: 12
slides: [57, 60]
robot: planar_2r
lab:
  q: [0.4, -0.9]
  qd: [1.2, -0.5]
  c_form: christoffel
  controller: none
  gravity: true
  panels: [spatial, matrices]
  plots: [theta]

steps:
  - id: big-matrices
    text:
      pt: "Estado congelado em θ = (0,4; −0,9) rad, θ̇ = (1,2; −0,5) rad/s. Na pasta Operadores espaciais: Φ é 12 × 12, triangular inferior por blocos 6 × 6, com 𝓘 na diagonal e um só bloco fora dela, Φ₂₁ = [𝓘, −p₁₂×; 0, 𝓘] com p₁₂ = (0,389; 0; 0,921) m; H é 12 × 2, com h = (0; 1; 0) nas linhas angulares; M é bloco-diagonal (m₁ = 2 kg, m₂ = 1,5 kg nos blocos lineares); E é 12 × 6 e só o bloco 1 é não nulo; B só no bloco 2."
      en: "State frozen at θ = (0.4, −0.9) rad, θ̇ = (1.2, −0.5) rad/s. In the Spatial operators folder: Φ is 12 × 12, block lower-triangular in 6 × 6 blocks, with 𝓘 on the diagonal and a single block below it, Φ₂₁ = [𝓘, −p₁₂×; 0, 𝓘] with p₁₂ = (0.389, 0, 0.921) m; H is 12 × 2, with h = (0, 1, 0) in the angular rows; M is block diagonal (m₁ = 2 kg, m₂ = 1.5 kg in the linear blocks); E is 12 × 6 and only block 1 is non-zero; B only block 2."
    setup: {q: [0.4, -0.9], qd: [1.2, -0.5], controller: none, panels: [spatial], play: false}
  - id: four-identities
    text:
      pt: "As quatro identidades: H*Φ*MΦH = M(θ) = [1,5477, −0,1495; −0,1495, 0,3205] kg·m², H*Φ*(MΦa + b) = C θ̇ = (−0,3543; −0,5371) N·m, H*Φ*MΦEα₀ = G = (−4,3850; 5,1655) N·m e H*Φ*B = Jᵀ. Compare com a pasta Matrizes (o caminho de Lagrange): os resíduos ficam entre 10⁻¹⁶ e 10⁻¹⁵. Em a, só a₂ é não nulo: a centrípeta −θ̇₁² p₁₂ = (−0,561; 0; −1,326) m/s²."
      en: "The four identities: H*Φ*MΦH = M(θ) = [1.5477, −0.1495; −0.1495, 0.3205] kg·m², H*Φ*(MΦa + b) = C θ̇ = (−0.3543, −0.5371) N·m, H*Φ*MΦEα₀ = G = (−4.3850, 5.1655) N·m and H*Φ*B = Jᵀ. Compare with the Matrices folder (the Lagrangian route): the residuals stay between 10⁻¹⁶ and 10⁻¹⁵. In a, only a₂ is non-zero: the centripetal −θ̇₁² p₁₂ = (−0.561, 0, −1.326) m/s²."
    setup: {q: [0.4, -0.9], qd: [1.2, -0.5], controller: none, panels: [spatial, matrices], play: false}
  - id: in-motion
    text:
      pt: "Solte o braço (τ = 0). Os blocos de Φ, M, B, a e b mudam a cada quadro, porque p₁₂, r_c e as inércias nos eixos do mundo giram com θ; os quatro resíduos continuam no nível do arredondamento. M(θ) só depende de θ₂, mas os blocos de M dependem de θ₁ também: a soma Σ J_iᵀ M_i J_i cancela essa dependência."
      en: "Let the arm go (τ = 0). The blocks of Φ, M, B, a and b change at every frame, because p₁₂, r_c and the inertias in world axes turn with θ; the four residuals stay at rounding level. M(θ) depends on θ₂ only, but the blocks of M depend on θ₁ too: the sum Σ J_iᵀ M_i J_i cancels that dependence."
    setup: {q: [0.4, -0.9], qd: [1.2, -0.5], controller: none, panels: [spatial, matrices], plots: [theta], play: true}
  - id: at-rest-gravity
    text:
      pt: "Parado, com PD + gravidade segurando o braço: θ̇ = 0 dá a = b = 0 e C θ̇ = 0; o torque é só G = H*Φ*MΦEα₀ = (−4,3850; 5,1655) N·m, com α₀ = (0; 0; +9,81; 0; 0; 0) m/s², a base subindo. Com o α₀ = [g; 0] dos slides o produto daria −G."
      en: "At rest, with PD + gravity holding the arm: θ̇ = 0 gives a = b = 0 and C θ̇ = 0; the torque is G = H*Φ*MΦEα₀ = (−4.3850, 5.1655) N·m alone, with α₀ = (0, 0, +9.81, 0, 0, 0) m/s², the base rising. With the slides' α₀ = [g; 0] the product would give −G."
    setup: {q: [0.4, -0.9], qd: [0.0, 0.0], controller: pd_gravity, gains: {K_p: 50.0, K_d: 10.0}, panels: [spatial, split], play: true}
  - id: spatial-arm
    text:
      pt: "Braço espacial 3R: agora Φ, M são 18 × 18, H é 18 × 3 e Jᵀ = H*Φ*B é 3 × 6. A parte angular da linha da cintura é (0; 0; 1); as do ombro e do cotovelo são horizontais. Solte o braço e veja as quatro identidades valerem em qualquer pose."
      en: "Spatial 3R arm: now Φ and M are 18 × 18, H is 18 × 3 and Jᵀ = H*Φ*B is 3 × 6. The angular part of the waist row is (0, 0, 1); those of the shoulder and elbow are horizontal. Let the arm go and watch the four identities hold in every pose."
    setup: {robot: spatial_3r, controller: none, panels: [spatial, matrices], play: true}

exercises:
  - id: m11-from-operators
    text:
      pt: "Braço 2R do laboratório com a massa do elo 2 trocada para m₂ = {m2} kg (centro de massa e I^c₂ iguais: r₂ = 0,4 m, l₁ = 1,0 m, I^c_{2zz} = 0,08045 kg·m²; elo 1: m₁ = 2 kg, r₁ = 0,5 m, I^c_{1zz} = 0,1672667 kg·m²). Calcule M₁₁ = (H*Φ*MΦH)₁₁ em θ = ({q1}; {q2}) rad."
      en: "The lab's 2R arm with link 2's mass changed to m₂ = {m2} kg (same centre of mass and I^c₂: r₂ = 0.4 m, l₁ = 1.0 m, I^c_{2zz} = 0.08045 kg·m²; link 1: m₁ = 2 kg, r₁ = 0.5 m, I^c_{1zz} = 0.1672667 kg·m²). Compute M₁₁ = (H*Φ*MΦH)₁₁ at θ = ({q1}, {q2}) rad."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      m2: {min: 0.5, max: 3.0, digits: 2}
    answer:
      quantity: spatial.mass_matrix
      q: [q1, q2]
      edits: {link2: {mass: m2}}
      entry: [0, 0]
    unit: "kg·m²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-5}
    hint:
      pt: "A coluna 1 de ΦH empilha J₁ e J₂ para a junta 1; então M₁₁ = Σ_i (coluna 1 de J_i)ᵀ M_i (coluna 1 de J_i), que é π₁ + 2π₂ sen θ₂ com π₁ = I^c_{1zz} + m₁r₁² + I^c_{2zz} + m₂r₂² + m₂l₁² e π₂ = m₂r₂l₁. θ₁ não entra."
      en: "Column 1 of ΦH stacks J₁ and J₂ for joint 1; so M₁₁ = Σ_i (column 1 of J_i)ᵀ M_i (column 1 of J_i), which is π₁ + 2π₂ sin θ₂ with π₁ = I^c_{1zz} + m₁r₁² + I^c_{2zz} + m₂r₂² + m₂l₁² and π₂ = m₂r₂l₁. θ₁ does not enter."
    solution:
      pt: "π₁ = 0,747717 + 1,16 · {m2}, π₂ = 0,4 · {m2}; M₁₁ = π₁ + 2π₂ sen({q2}) = 0,747717 + 1,16 · {m2} + 0,8 · {m2} · sen({q2}) = {answer} kg·m²."
      en: "π₁ = 0.747717 + 1.16 · {m2}, π₂ = 0.4 · {m2}; M₁₁ = π₁ + 2π₂ sin({q2}) = 0.747717 + 1.16 · {m2} + 0.8 · {m2} · sin({q2}) = {answer} kg·m²."

  - id: g1-from-operators
    text:
      pt: "Mesmo braço 2R com m₂ = {m2} kg (m₁ = 2 kg, r₁ = 0,5 m, l₁ = 1,0 m, r₂ = 0,4 m, g = 9,81 m/s²). Calcule G₁ = (H*Φ*MΦEα₀)₁ em θ = ({q1}; {q2}) rad, com α₀ = [−g; 0]."
      en: "Same 2R arm with m₂ = {m2} kg (m₁ = 2 kg, r₁ = 0.5 m, l₁ = 1.0 m, r₂ = 0.4 m, g = 9.81 m/s²). Compute G₁ = (H*Φ*MΦEα₀)₁ at θ = ({q1}, {q2}) rad, with α₀ = [−g; 0]."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      m2: {min: 0.5, max: 3.0, digits: 2}
    answer:
      quantity: spatial.gravity
      q: [q1, q2]
      edits: {link2: {mass: m2}}
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-4}
    hint:
      pt: "ΦEα₀ dá a todo elo a aceleração +g para cima; M transforma isso no peso de cada elo, Φ* leva os pesos para a junta 1 e H* pega o momento ao longo do eixo: G₁ = −π₄ sen θ₁ + π₅ cos(θ₁ + θ₂), com π₄ = (m₁r₁ + m₂l₁) g e π₅ = m₂r₂g (x₀ aponta para cima)."
      en: "ΦEα₀ gives every link the upward acceleration +g; M turns it into each link's weight, Φ* carries the weights to joint 1 and H* takes the moment along the axis: G₁ = −π₄ sin θ₁ + π₅ cos(θ₁ + θ₂), with π₄ = (m₁r₁ + m₂l₁) g and π₅ = m₂r₂g (x₀ points up)."
    solution:
      pt: "π₄ = 9,81 (1 + {m2}), π₅ = 3,924 · {m2}; G₁ = −9,81 (1 + {m2}) sen({q1}) + 3,924 · {m2} · cos({q1} + {q2}) = {answer} N·m."
      en: "π₄ = 9.81 (1 + {m2}), π₅ = 3.924 · {m2}; G₁ = −9.81 (1 + {m2}) sin({q1}) + 3.924 · {m2} · cos({q1} + {q2}) = {answer} N·m."

  - id: cqd1-from-operators
    text:
      pt: "Braço 2R do laboratório (π₂ = m₂r₂l₁ = 0,6 kg·m²). Calcule (C θ̇)₁ = (H*Φ*(MΦa + b))₁ em θ = ({q1}; {q2}) rad, θ̇ = ({qd1}; {qd2}) rad/s."
      en: "The lab's 2R arm (π₂ = m₂r₂l₁ = 0.6 kg·m²). Compute (C θ̇)₁ = (H*Φ*(MΦa + b))₁ at θ = ({q1}, {q2}) rad, θ̇ = ({qd1}, {qd2}) rad/s."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      qd1: {min: -2.0, max: 2.0, digits: 2}
      qd2: {min: 0.3, max: 2.0, digits: 2}
    answer:
      quantity: spatial.coriolis_vector
      q: [q1, q2]
      qd: [qd1, qd2]
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-4}
    hint:
      pt: "O produto dá o vetor C θ̇, o mesmo para qualquer C válido. No 2R, (C θ̇)₁ = π₂ cos θ₂ (2θ̇₁θ̇₂ + θ̇₂²); θ₁ não entra."
      en: "The product gives the vector C θ̇, the same for every valid C. On the 2R arm, (C θ̇)₁ = π₂ cos θ₂ (2θ̇₁θ̇₂ + θ̇₂²); θ₁ does not enter."
    solution:
      pt: "(C θ̇)₁ = 0,6 cos({q2}) (2 · {qd1} · {qd2} + {qd2}²) = {answer} N·m."
      en: "(C θ̇)₁ = 0.6 cos({q2}) (2 · {qd1} · {qd2} + {qd2}²) = {answer} N·m."

  - id: jt-entry
    text:
      pt: "Braço 2R (l₁ = 1,0 m, l₂ = 0,8 m; θ₁ medido a partir da vertical, a ponta em z = l₁ cos θ₁ + l₂ sen(θ₁ + θ₂) acima da junta 1). A entrada (1, 3) de Jᵀ = H*Φ*B é o torque na junta 1 por newton de força vertical que a ponta faz no ambiente. Calcule-a em θ = ({q1}; {q2}) rad."
      en: "2R arm (l₁ = 1.0 m, l₂ = 0.8 m; θ₁ measured from the vertical, the tip at z = l₁ cos θ₁ + l₂ sin(θ₁ + θ₂) above joint 1). Entry (1, 3) of Jᵀ = H*Φ*B is the torque at joint 1 per newton of vertical force the tip applies on the environment. Compute it at θ = ({q1}, {q2}) rad."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
    answer:
      quantity: spatial.jacobian_transpose
      q: [q1, q2]
      entry: [0, 2]
    unit: "m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-5}
    hint:
      pt: "Bᵀ Φ H = J, então (Jᵀ)₁₃ = J₃₁ = ∂z_ponta/∂θ₁, a velocidade vertical da ponta por rad/s da junta 1."
      en: "Bᵀ Φ H = J, so (Jᵀ)₁₃ = J₃₁ = ∂z_tip/∂θ₁, the tip's vertical velocity per rad/s of joint 1."
    solution:
      pt: "(Jᵀ)₁₃ = −l₁ sen θ₁ + l₂ cos(θ₁ + θ₂) = −sen({q1}) + 0,8 cos({q1} + {q2}) = {answer} m."
      en: "(Jᵀ)₁₃ = −l₁ sin θ₁ + l₂ cos(θ₁ + θ₂) = −sin({q1}) + 0.8 cos({q1} + {q2}) = {answer} m."

checks:
  - id: mass-matrix-vs-lagrange
    text:
      pt: "2R: H*Φ*MΦH com as matrizes empilhadas = M(θ) do motor lagrangiano (Σ Jᵢᵀ M̄ᵢ Jᵢ)."
      en: "2R: H*Φ*MΦH with the stacked matrices = M(θ) from the Lagrangian engine (Σ Jᵢᵀ M̄ᵢ Jᵢ)."
    a: {quantity: spatial.mass_matrix, q: [0.4, -0.9]}
    b: {quantity: mass_matrix, q: [0.4, -0.9]}
    tolerance: 1.0e-12
  - id: mass-matrix-vs-closed-form
    text:
      pt: "2R: H*Φ*MΦH = a forma fechada [[π₁ + 2π₂ sθ₂, π₃ + π₂ sθ₂], [π₃ + π₂ sθ₂, π₃]] da aula 10."
      en: "2R: H*Φ*MΦH = lesson 10's closed form [[π₁ + 2π₂ sθ₂, π₃ + π₂ sθ₂], [π₃ + π₂ sθ₂, π₃]]."
    a: {quantity: spatial.mass_matrix, q: [0.4, -0.9]}
    b: {quantity: closed.planar_2r.M, q: [0.4, -0.9]}
    tolerance: 1.0e-12
  - id: coriolis-vs-christoffel
    text:
      pt: "Braço espacial 3R: H*Φ*(MΦa + b) = C θ̇ com C de Christoffel, montado das derivadas de M."
      en: "Spatial 3R arm: H*Φ*(MΦa + b) = C θ̇ with Christoffel's C, built from the derivatives of M."
    a: {quantity: spatial.coriolis_vector, robot: spatial_3r, q: [0.3, -0.6, 1.2], qd: [0.8, -0.5, 1.1]}
    b: {quantity: coriolis_vector, robot: spatial_3r, q: [0.3, -0.6, 1.2], qd: [0.8, -0.5, 1.1], form: christoffel}
    tolerance: 1.0e-12
  - id: gravity-vs-potential
    text:
      pt: "Braço espacial 3R: H*Φ*MΦEα₀ com α₀ = [−g; 0] = G(θ) = Σ J_ciᵀ(−m_i g), o gradiente da energia potencial."
      en: "Spatial 3R arm: H*Φ*MΦEα₀ with α₀ = [−g; 0] = G(θ) = Σ J_ciᵀ(−m_i g), the gradient of the potential energy."
    a: {quantity: spatial.gravity, robot: spatial_3r, q: [0.3, -0.6, 1.2]}
    b: {quantity: gravity_vector, robot: spatial_3r, q: [0.3, -0.6, 1.2]}
    tolerance: 1.0e-12
  - id: jacobian-transpose-row
    text:
      pt: "Braço espacial 3R: a linha 2 de H*Φ*B é a coluna 2 de J, isto é J e₂, que a varredura para frente dá com θ̇ = e₂ = (0; 1; 0) (V da ponta)."
      en: "Spatial 3R arm: row 2 of H*Φ*B is column 2 of J, that is J e₂, which the forward sweep gives with θ̇ = e₂ = (0, 1, 0) (the tip's V)."
    a: {quantity: spatial.jacobian_transpose, robot: spatial_3r, q: [0.3, -0.6, 1.2], entry: [1]}
    b: {quantity: recursion.jacobian_times, robot: spatial_3r, q: [0.3, -0.6, 1.2], x: [0.0, 1.0, 0.0]}
    tolerance: 1.0e-12
  - id: jacobian-transpose-entry
    text:
      pt: "2R: a entrada (1, 3) de H*Φ*B = a entrada (3, 1) do jacobiano geométrico J(θ) montado diretamente."
      en: "2R: entry (1, 3) of H*Φ*B = entry (3, 1) of the geometric Jacobian J(θ) built directly."
    a: {quantity: spatial.jacobian_transpose, q: [0.4, -0.9], entry: [0, 2]}
    b: {quantity: ee_jacobian, q: [0.4, -0.9], entry: [2, 0]}
    tolerance: 1.0e-12
  - id: puma-mass-matrix
    text:
      pt: "Puma 560: H*Φ*MΦH com matrizes 36 × 36 (rotores incluídos nas inércias) = M(θ) do motor lagrangiano (entradas até ~6 kg·m²: tolerância 1e-10)."
      en: "Puma 560: H*Φ*MΦH with 36 × 36 matrices (rotors folded into the inertias) = M(θ) from the Lagrangian engine (entries up to ~6 kg·m²: tolerance 1e-10)."
    a: {quantity: spatial.mass_matrix, robot: puma560, q: [0.2, 0.5, -1.0, 0.3, 0.8, -0.4]}
    b: {quantity: mass_matrix, robot: puma560, q: [0.2, 0.5, -1.0, 0.3, 0.8, -0.4]}
    tolerance: 1.0e-10
