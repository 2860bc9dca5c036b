id: 2
title: {pt: "O tensor de inércia", en: "The inertia tensor"}
syllabus: 2
slides: [9, 14]
robot: free_box
lab:
  q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
  qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  controller: none
  gravity: false
  panels: [editor, matrices]
steps:
  - id: caixa
    text:
      pt: "Editor de inércia, elo box, 'caixa l × w × h' = 0,3 × 0,2 × 0,1 m, m = 2 kg. Ligue 'CoM e elipsoides de inércia' na Cena. I_c = diag(0,00833; 0,01667; 0,02167) kg·m²: os momentos principais são três valores distintos, e o elipsoide é mais comprido ao longo de x, o eixo de menor momento."
      en: "Inertia editor, link box, 'box l × w × h' = 0.3 × 0.2 × 0.1 m, m = 2 kg. Turn on 'CoM and inertia ellipsoids' in the Scene. I_c = diag(0.00833, 0.01667, 0.02167) kg·m²: the principal moments are three distinct values, and the ellipsoid is longest along x, the axis of smallest moment."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], controller: none}
  - id: eixos-paralelos
    text:
      pt: "Digite r_c = (0,1; 0; 0,05) m. O editor mostra I^i em torno de O: I_xx = 0,01333, I_yy = 0,04167, I_zz = 0,04167 e I_xz = −m r_x r_z = −0,01 kg·m². Em Matrizes ao vivo, o bloco angular de M (ordem z, y, x) traz os mesmos números."
      en: "Type r_c = (0.1, 0, 0.05) m. The editor shows I^i about O: I_xx = 0.01333, I_yy = 0.04167, I_zz = 0.04167 and I_xz = −m r_x r_z = −0.01 kg·m². In Live matrices, the angular block of M (order z, y, x) carries the same numbers."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], controller: none}
  - id: mudanca-de-referencial
    text:
      pt: "Volte r_c a zero e gire o sólido: orientação (roll, pitch, yaw) = (0, 0, 30)°. I_c = R I_sólido Rᵀ ganha I_xy ≠ 0, mas os momentos principais listados pelo editor não mudam."
      en: "Set r_c back to zero and turn the solid: orientation (roll, pitch, yaw) = (0, 0, 30)°. I_c = R I_solid Rᵀ gains I_xy ≠ 0, but the principal moments the editor lists do not change."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], controller: none}
  - id: outros-solidos
    text:
      pt: "Cilindro r = 0,05 m, h = 0,3 m, 2 kg: I_c = diag(0,01625; 0,01625; 0,0025). Esfera r = 0,1 m: 0,008 𝓘. Barra fina l = 0,3 m: diag(0,015; 0,015; 0) e M(θ) fica singular (nenhuma inércia em torno do eixo da barra)."
      en: "Cylinder r = 0.05 m, h = 0.3 m, 2 kg: I_c = diag(0.01625, 0.01625, 0.0025). Sphere r = 0.1 m: 0.008 𝓘. Thin rod l = 0.3 m: diag(0.015, 0.015, 0) and M(θ) becomes singular (no inertia about the rod's axis)."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], controller: none}
  - id: valores-impossiveis
    text:
      pt: "Em 'tensor digitado', ponha Ixx, Iyy, Izz = 0,01; 0,01; 0,03: é positiva definida, mas 0,01 + 0,01 < 0,03 viola a desigualdade triangular. O editor recusa e explica; o mesmo com massa negativa."
      en: "In 'typed tensor', enter Ixx, Iyy, Izz = 0.01, 0.01, 0.03: it is positive definite, but 0.01 + 0.01 < 0.03 violates the triangle inequality. The editor refuses and explains; likewise for a negative mass."
    setup: {q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], qd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], controller: none}
exercises:
  - id: caixa-izz
    text:
      pt: "Uma caixa homogênea tem massa {m} kg, comprimento l = {l} m (x), largura w = {w} m (y) e altura h = {h} m (z). Calcule I^c_zz em torno do centro de massa."
      en: "A homogeneous box has mass {m} kg, length l = {l} m (x), width w = {w} m (y) and height h = {h} m (z). Compute I^c_zz about its centre of mass."
    params:
      m: {min: 0.5, max: 5.0, digits: 2}
      l: {min: 0.1, max: 0.6, digits: 3}
      w: {min: 0.05, max: 0.4, digits: 3}
      h: {min: 0.02, max: 0.2, digits: 3}
    answer:
      quantity: closed.box_inertia
      mass: m
      size: [l, w, h]
      entry: [2, 2]
    unit: "kg·m²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-8}
    hint:
      pt: "(I^c)_c = m/12 · diag(w² + h², l² + h², l² + w²): a entrada zz soma as duas dimensões perpendiculares a z (não 'l² + av²', que é erro de OCR)."
      en: "(I^c)_c = m/12 · diag(w² + h², l² + h², l² + w²): the zz entry adds the two dimensions perpendicular to z (not 'l² + av²', an OCR error)."
    solution:
      pt: "I^c_zz = {m}/12 · ({l}² + {w}²) = {answer} kg·m²."
      en: "I^c_zz = {m}/12 · ({l}² + {w}²) = {answer} kg·m²."
  - id: eixo-paralelo-zz
    text:
      pt: "A caixa da aula (2 kg; I^c = diag(0,008333; 0,016667; 0,021667) kg·m²) tem o centro de massa em r_c = ({rx}, {ry}, 0) m a partir do ponto O. Calcule I^O_zz."
      en: "The lesson's box (2 kg; I^c = diag(0.008333, 0.016667, 0.021667) kg·m²) has its centre of mass at r_c = ({rx}, {ry}, 0) m from the point O. Compute I^O_zz."
    params:
      rx: {min: -0.3, max: 0.3, digits: 3}
      ry: {min: -0.3, max: 0.3, digits: 3}
    answer:
      quantity: closed.parallel_axis
      mass: 2.0
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      r: [rx, ry, 0.0]
      entry: [2, 2]
    unit: "kg·m²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-8}
    hint:
      pt: "I^O = I^c + m(‖r_c‖² 𝓘 − r_c r_cᵀ); na entrada zz sobra m(r_x² + r_y²), a distância ao quadrado até o eixo z."
      en: "I^O = I^c + m(‖r_c‖² 𝓘 − r_c r_cᵀ); the zz entry keeps m(r_x² + r_y²), the squared distance to the z axis."
    solution:
      pt: "I^O_zz = 0,021667 + 2 · ({rx}² + {ry}²) = {answer} kg·m²."
      en: "I^O_zz = 0.021667 + 2 · ({rx}² + {ry}²) = {answer} kg·m²."
  - id: eixo-paralelo-xy
    text:
      pt: "Mesma caixa, agora com r_c = ({rx}, {ry}, {rz}) m. Calcule a entrada (1, 2) da matriz I^O, isto é I^O_xy, com o seu sinal."
      en: "Same box, now with r_c = ({rx}, {ry}, {rz}) m. Compute entry (1, 2) of the matrix I^O, that is I^O_xy, with its sign."
    params:
      rx: {min: 0.05, max: 0.3, digits: 3}
      ry: {min: -0.3, max: -0.05, digits: 3}
      rz: {min: -0.2, max: 0.2, digits: 3}
    answer:
      quantity: closed.parallel_axis
      mass: 2.0
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      r: [rx, ry, rz]
      entry: [0, 1]
    unit: "kg·m²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-8}
    hint:
      pt: "Fora da diagonal, ‖r_c‖² 𝓘 não contribui; sobra −m r_x r_y (e I^c_xy = 0 para a caixa alinhada)."
      en: "Off the diagonal, ‖r_c‖² 𝓘 does not contribute; what is left is −m r_x r_y (and I^c_xy = 0 for the aligned box)."
    solution:
      pt: "I^O_xy = 0 − 2 · {rx} · ({ry}) = {answer} kg·m² (r_z não entra nesta entrada)."
      en: "I^O_xy = 0 − 2 · {rx} · ({ry}) = {answer} kg·m² (r_z does not enter this entry)."
  - id: cilindro-ixx
    text:
      pt: "Um cilindro maciço homogêneo tem massa {m} kg, raio {r} m e altura {h} m (eixo z). Calcule I^c_xx em torno do centro."
      en: "A homogeneous solid cylinder has mass {m} kg, radius {r} m and height {h} m (axis z). Compute I^c_xx about its centre."
    params:
      m: {min: 0.5, max: 5.0, digits: 2}
      r: {min: 0.02, max: 0.15, digits: 3}
      h: {min: 0.1, max: 0.8, digits: 3}
    answer:
      quantity: closed.cylinder_inertia
      mass: m
      radius: r
      height: h
      entry: [0, 0]
    unit: "kg·m²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-8}
    hint:
      pt: "(I^c)_c = m/12 · diag(3r² + h², 3r² + h², 6r²)."
      en: "(I^c)_c = m/12 · diag(3r² + h², 3r² + h², 6r²)."
    solution:
      pt: "I^c_xx = {m}/12 · (3 · {r}² + {h}²) = {answer} kg·m²."
      en: "I^c_xx = {m}/12 · (3 · {r}² + {h}²) = {answer} kg·m²."
checks:
  - id: caixa-formula-vs-integral
    text:
      pt: "A fórmula da caixa, m/12 · diag(w² + h², l² + h², l² + w²), = a integração exata do mesmo sólido (malha de 12 triângulos, teorema da divergência)."
      en: "The box formula, m/12 · diag(w² + h², l² + h², l² + w²), = exact integration of the same solid (12-triangle mesh, divergence theorem)."
    a: {quantity: closed.box_inertia, mass: 2.0, size: [0.3, 0.2, 0.1]}
    b: {quantity: numeric.solid_inertia, shape: box, mass: 2.0, size: [0.3, 0.2, 0.1]}
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: cilindro-formula-vs-malha
    text:
      pt: "A fórmula do cilindro (slide 14) = a integração de um cilindro poligonal fino (erro da discretização da seção ≈ 1e-4 relativo)."
      en: "The cylinder formula (slide 14) = integration of a finely faceted cylinder (section discretisation error ≈ 1e-4 relative)."
    a: {quantity: closed.cylinder_inertia, mass: 2.0, radius: 0.05, height: 0.3}
    b: {quantity: numeric.solid_inertia, shape: cylinder, mass: 2.0, radius: 0.05, height: 0.3}
    tolerance: {rel: 1.0e-3, abs: 1.0e-9}
  - id: esfera-formula-vs-malha
    text:
      pt: "(2/5) m r² 𝓘 = a integração de uma icosfera (erro de facetamento ≈ 4e-4 relativo)."
      en: "(2/5) m r² 𝓘 = integration of an icosphere (faceting error ≈ 4e-4 relative)."
    a: {quantity: closed.sphere_inertia, mass: 2.0, radius: 0.1}
    b: {quantity: numeric.solid_inertia, shape: sphere, mass: 2.0, radius: 0.1}
    tolerance: {rel: 1.0e-3, abs: 1.0e-9}
  - id: eixo-paralelo-vs-motor-xx
    text:
      pt: "I^O_xx pelo teorema dos eixos paralelos = a entrada (roll, roll) da matriz de massa do motor, com o centro de massa da caixa em r_c = (0,1; −0,05; 0,2) m e os ângulos nulos."
      en: "I^O_xx from the parallel-axis theorem = the (roll, roll) entry of the engine's mass matrix, with the box's centre of mass at r_c = (0.1, −0.05, 0.2) m and the angles at zero."
    a:
      quantity: closed.parallel_axis
      mass: 2.0
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      r: [0.1, -0.05, 0.2]
      entry: [0, 0]
    b:
      quantity: mass_matrix
      q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
      edits: {box: {com: [0.1, -0.05, 0.2]}}
      entry: [5, 5]
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: eixo-paralelo-vs-motor-xz
    text:
      pt: "O produto I^O_xz = −m r_x r_z pelo teorema = a entrada (roll, yaw) da matriz de massa do motor, no mesmo caso."
      en: "The product I^O_xz = −m r_x r_z from the theorem = the (roll, yaw) entry of the engine's mass matrix, in the same case."
    a:
      quantity: closed.parallel_axis
      mass: 2.0
      inertia: [[0.008333333333, 0.0, 0.0], [0.0, 0.01666666667, 0.0], [0.0, 0.0, 0.02166666667]]
      r: [0.1, -0.05, 0.2]
      entry: [0, 2]
    b:
      quantity: mass_matrix
      q: [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
      edits: {box: {com: [0.1, -0.05, 0.2]}}
      entry: [5, 3]
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
  - id: mudanca-de-referencial
    text:
      pt: "Com I_b = diag(0,01; 0,02; 0,025) e a caixa girada de 90° em yaw, (I)_0 = R I_b Rᵀ = diag(0,02; 0,01; 0,025). K do motor = ½ m v² + ½ ωᵀ (I)_0 ω com ω = (−θ̇_pitch, θ̇_roll, θ̇_yaw) nos eixos do mundo."
      en: "With I_b = diag(0.01, 0.02, 0.025) and the box turned 90° in yaw, (I)_0 = R I_b Rᵀ = diag(0.02, 0.01, 0.025). The engine's K = ½ m v² + ½ ωᵀ (I)_0 ω with ω = (−θ̇_pitch, θ̇_roll, θ̇_yaw) in world axes."
    a:
      quantity: kinetic_energy
      q: [0.0, 0.0, 0.5, 1.5707963267948966, 0.0, 0.0]
      qd: [0.5, -0.25, 1.0, 2.0, -1.5, 3.0]
      edits: {box: {inertia: [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.025]]}}
    b:
      quantity: closed.kinetic_energy_body
      mass: 2.0
      inertia: [[0.02, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.025]]
      v_c: [0.5, -0.25, 1.0]
      w: [1.5, 3.0, 2.0]
    tolerance: {rel: 1.0e-12, abs: 1.0e-12}
