id: 1
title: {pt: "Energia cinética de um corpo rígido", en: "Kinetic energy of a rigid body"}
syllabus: 1
slides: [2, 8]
robot: free_box
lab:
  q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
  qd: [0.5, -0.25, 0.0, 0.0, 0.0, 0.0]
  controller: none
  gravity: false
  panels: [matrices, editor, plots]
  plots: [energy]
steps:
  - id: so-translacao
    text:
      pt: "Só translação: θ̇ = (0,5; −0,25; 0; 0; 0; 0). No gráfico Energia, K = ½ m‖v‖² = ½ · 2 · 0,3125 = 0,3125 J; a orientação não importa quando ω = 0."
      en: "Translation only: θ̇ = (0.5, −0.25, 0, 0, 0, 0). In the Energy plot, K = ½ m‖v‖² = ½ · 2 · 0.3125 = 0.3125 J; orientation does not matter when ω = 0."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.5, -0.25, 0.0, 0.0, 0.0, 0.0], controller: none}
  - id: so-rotacao
    text:
      pt: "Só rotação: 2 rad/s na junta yaw (eixo z), com C sobre o eixo. K = ½ I_zz ω² ≈ ½ · 0,02167 · 4 ≈ 0,0433 J."
      en: "Rotation only: 2 rad/s on the yaw joint (z axis), with C on the axis. K = ½ I_zz ω² ≈ ½ · 0.02167 · 4 ≈ 0.0433 J."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.0, 0.0, 0.0, 2.0, 0.0, 0.0], controller: none}
  - id: afastar-cm
    text:
      pt: "No Editor de inércia, elo box, digite r_c = (0,1; 0; 0) m e aplique. Com a mesma rotação K passa a ≈ 0,0833 J: agora v_O = 0 mas C anda, e I^O_zz = I^c_zz + m · 0,1²."
      en: "In the Inertia editor, link box, type r_c = (0.1, 0, 0) m and apply. With the same rotation K becomes ≈ 0.0833 J: now v_O = 0 but C moves, and I^O_zz = I^c_zz + m · 0.1²."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.0, 0.0, 0.0, 2.0, 0.0, 0.0], controller: none}
  - id: matriz-slide-8
    text:
      pt: "Em Matrizes ao vivo, com os ângulos nulos, M(θ) é a matriz 6×6 do slide 8 (colunas angulares na ordem z, y, x). Calcule ½ θ̇ᵀ M θ̇ à mão e compare com K no gráfico."
      en: "In Live matrices, with the angles at zero, M(θ) is the 6×6 matrix of slide 8 (angular columns in the order z, y, x). Work out ½ θ̇ᵀ M θ̇ and compare it with K in the plot."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.5, 0.0, 0.0, 2.0, 0.0, 0.0], controller: none}
  - id: movimento-livre
    text:
      pt: "Iniciar sem torque e sem gravidade: a caixa translada e gira sozinha, e a curva de K fica plana (nenhuma força realiza trabalho, W₁₂ = K₂ − K₁ = 0)."
      en: "Play with no torque and no gravity: the box translates and spins on its own, and the K curve stays flat (no force does work, W₁₂ = K₂ − K₁ = 0)."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.2, 0.0, 0.0, 2.0, 0.0, 1.0], controller: none, gravity: false, play: true}
exercises:
  - id: k-translacao-rotacao
    text:
      pt: "A caixa da aula (2 kg, 0,3 × 0,2 × 0,1 m, C na origem O do seu referencial, ângulos nulos) tem v_c = ({vx}, {vy}, 0) m/s e gira com ω = (0, 0, {wz}) rad/s. Calcule K."
      en: "The lesson's box (2 kg, 0.3 × 0.2 × 0.1 m, C at the origin O of its frame, angles at zero) has v_c = ({vx}, {vy}, 0) m/s and spins with ω = (0, 0, {wz}) rad/s. Compute K."
    params:
      vx: {min: -1.0, max: 1.0, digits: 2}
      vy: {min: -1.0, max: 1.0, digits: 2}
      wz: {min: 0.5, max: 4.0, digits: 2}
    answer:
      quantity: kinetic_energy
      q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
      qd: [vx, vy, 0.0, wz, 0.0, 0.0]
    unit: "J"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "Em P = C o acoplamento some: K = ½ m‖v_c‖² + ½ ωᵀ I^c ω, com I^c_zz = m(l² + w²)/12."
      en: "At P = C the coupling vanishes: K = ½ m‖v_c‖² + ½ ωᵀ I^c ω, with I^c_zz = m(l² + w²)/12."
    solution:
      pt: "I^c_zz = 2 · (0,09 + 0,04)/12 ≈ 0,021667 kg·m². K = ½ · 2 · ({vx}² + {vy}²) + ½ · 0,021667 · {wz}² = {answer} J."
      en: "I^c_zz = 2 · (0.09 + 0.04)/12 ≈ 0.021667 kg·m². K = ½ · 2 · ({vx}² + {vy}²) + ½ · 0.021667 · {wz}² = {answer} J."
  - id: k-a-partir-de-o
    text:
      pt: "A mesma caixa tem agora o centro de massa em r_c = ({rx}, 0, 0) m a partir de O. O ponto O se move com v_O = (0, {vy}, 0) m/s e ω = (0, 0, {wz}) rad/s. Calcule K pela fórmula do slide 8 (a partir de O)."
      en: "The same box now has its centre of mass at r_c = ({rx}, 0, 0) m from O. The point O moves with v_O = (0, {vy}, 0) m/s and ω = (0, 0, {wz}) rad/s. Compute K with the formula of slide 8 (from O)."
    params:
      rx: {min: 0.05, max: 0.3, digits: 3}
      vy: {min: -1.0, max: 1.0, digits: 2}
      wz: {min: 0.5, max: 4.0, digits: 2}
    answer:
      quantity: closed.kinetic_energy_point
      mass: 2.0
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      r: [rx, 0.0, 0.0]
      v_o: [0.0, vy, 0.0]
      w: [0.0, 0.0, wz]
    unit: "J"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "K = ½ m‖v_O‖² + v_O · (ω × m r_c) + ½ ωᵀ I^O ω, com I^O_zz = I^c_zz + m r_x². Confira com v_c = v_O + ω × r_c."
      en: "K = ½ m‖v_O‖² + v_O · (ω × m r_c) + ½ ωᵀ I^O ω, with I^O_zz = I^c_zz + m r_x². Cross-check with v_c = v_O + ω × r_c."
    solution:
      pt: "ω × r_c = (0, {wz} · {rx}, 0), logo o acoplamento vale m · {vy} · {wz} · {rx}. K = ½ · 2 · {vy}² + 2 · {vy} · {wz} · {rx} + ½ (0,021667 + 2 · {rx}²) {wz}² = {answer} J. Pelo centro de massa: v_c = (0, {vy} + {wz} · {rx}, 0) dá o mesmo número."
      en: "ω × r_c = (0, {wz} · {rx}, 0), so the coupling is m · {vy} · {wz} · {rx}. K = ½ · 2 · {vy}² + 2 · {vy} · {wz} · {rx} + ½ (0.021667 + 2 · {rx}²) {wz}² = {answer} J. Through the centre of mass: v_c = (0, {vy} + {wz} · {rx}, 0) gives the same number."
  - id: k-pela-matriz
    text:
      pt: "Com os ângulos nulos, a caixa (C em O) gira com θ̇_yaw = {wz} rad/s e θ̇_roll = {wx} rad/s, sem translação. Use M(θ) (painel Matrizes ao vivo) para calcular K = ½ θ̇ᵀ M θ̇."
      en: "With the angles at zero, the box (C at O) spins with θ̇_yaw = {wz} rad/s and θ̇_roll = {wx} rad/s, without translation. Use M(θ) (Live matrices panel) to compute K = ½ θ̇ᵀ M θ̇."
    params:
      wz: {min: -3.0, max: 3.0, digits: 2}
      wx: {min: -3.0, max: 3.0, digits: 2}
    answer:
      quantity: kinetic_energy_matrix
      q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
      qd: [0.0, 0.0, 0.0, wz, 0.0, wx]
    unit: "J"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "Nos ângulos nulos ω = (θ̇_roll, θ̇_pitch, θ̇_yaw) e o bloco angular de M é I^c com as linhas e colunas na ordem z, y, x."
      en: "At zero angles ω = (θ̇_roll, θ̇_pitch, θ̇_yaw) and the angular block of M is I^c with rows and columns in the order z, y, x."
    solution:
      pt: "ω = ({wx}, 0, {wz}) e I^c é diagonal: K = ½ (I_xx {wx}² + I_zz {wz}²) = ½ (0,0083333 · {wx}² + 0,021667 · {wz}²) = {answer} J."
      en: "ω = ({wx}, 0, {wz}) and I^c is diagonal: K = ½ (I_xx {wx}² + I_zz {wz}²) = ½ (0.0083333 · {wx}² + 0.021667 · {wz}²) = {answer} J."
checks:
  - id: k-ponto-vs-centro
    text:
      pt: "K a partir de um ponto O (slide 8, com I^O pelo teorema dos eixos paralelos) = K pelo centro de massa, com v_c = v_O + ω × r_c calculado à parte (números exatos em binário)."
      en: "K from a point O (slide 8, with I^O from the parallel-axis theorem) = K through the centre of mass, with v_c = v_O + ω × r_c worked out separately (numbers exact in binary)."
    a:
      quantity: closed.kinetic_energy_point
      mass: 2.0
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      r: [0.25, -0.5, 0.125]
      v_o: [0.5, -1.0, 2.0]
      w: [1.0, 2.0, -3.0]
    b:
      quantity: closed.kinetic_energy_body
      mass: 2.0
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      v_c: [-0.75, -1.875, 1.0]
      w: [1.0, 2.0, -3.0]
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: k-elos-vs-matriz
    text:
      pt: "K somado elo a elo (½ m v_c² + ½ ωᵀ I_c ω) = ½ θ̇ᵀ M(θ) θ̇, numa orientação qualquer da caixa."
      en: "K summed link by link (½ m v_c² + ½ ωᵀ I_c ω) = ½ θ̇ᵀ M(θ) θ̇, at an arbitrary orientation of the box."
    a: {quantity: kinetic_energy, q: [0.1, -0.2, 0.5, 0.4, -0.3, 0.7], qd: [0.5, -0.3, 0.2, 1.2, -0.8, 2.0]}
    b: {quantity: kinetic_energy_matrix, q: [0.1, -0.2, 0.5, 0.4, -0.3, 0.7], qd: [0.5, -0.3, 0.2, 1.2, -0.8, 2.0]}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: k-cadeia-vs-corpo
    text:
      pt: "O motor da cadeia 3P+3R nos ângulos nulos = a fórmula do corpo livre com v_c = (θ̇₁, θ̇₂, θ̇₃) e ω = (θ̇₆, θ̇₅, θ̇₄)."
      en: "The 3P+3R chain engine at zero angles = the free-body formula with v_c = (θ̇₁, θ̇₂, θ̇₃) and ω = (θ̇₆, θ̇₅, θ̇₄)."
    a: {quantity: kinetic_energy, q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.5, -0.25, 1.0, 2.0, -1.5, 3.0]}
    b:
      quantity: closed.kinetic_energy_body
      mass: 2.0
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      v_c: [0.5, -0.25, 1.0]
      w: [3.0, -1.5, 2.0]
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: k-cm-deslocado
    text:
      pt: "Com o centro de massa deslocado de O (r_c = (0,1; −0,05; 0,2) m), o motor da cadeia = a fórmula do slide 8 a partir de O, com v_O = (θ̇₁, θ̇₂, θ̇₃)."
      en: "With the centre of mass moved away from O (r_c = (0.1, −0.05, 0.2) m), the chain engine = the slide-8 formula from O, with v_O = (θ̇₁, θ̇₂, θ̇₃)."
    a:
      quantity: kinetic_energy
      q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
      qd: [0.5, -0.25, 1.0, 2.0, -1.5, 3.0]
      edits: {box: {com: [0.1, -0.05, 0.2]}}
    b:
      quantity: closed.kinetic_energy_point
      mass: 2.0
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      r: [0.1, -0.05, 0.2]
      v_o: [0.5, -0.25, 1.0]
      w: [3.0, -1.5, 2.0]
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
