id: 7
title: {pt: "Propriedades do modelo", en: "Properties of the model"}
syllabus: 7
slides: [28, 31]
robot: planar_2r
lab:
  q: [0.5, -0.3]
  qd: [0.0, 0.0]
  c_form: slides
  controller: none
  gains: {K_d: 2.0}
  gravity: true
  friction: false
  panels: [matrices, plots]
  plots: [energy, power, passivity]

steps:
  - id: free-motion
    text:
      pt: "τ = 0 e sem atrito: solte o braço. K e P trocam energia e E = K + P fica plana; a deriva mostrada é só o erro do integrador (diminua Δt e ela cai como Δt⁴ com RK4). No gráfico de potência, dE/dt ≈ θ̇ᵀτ = 0."
      en: "τ = 0 and no friction: let the arm go. K and P trade energy and E = K + P stays flat; the drift shown is only the integrator's error (reduce Δt and it falls like Δt⁴ with RK4). In the power plot, dE/dt ≈ θ̇ᵀτ = 0."
    setup: {q: [0.5, -0.3], qd: [0.0, 0.0], controller: none, friction: false, play: true}
  - id: damping
    text:
      pt: "Mesmo início, agora com τ = −K_d θ̇ e K_d = 2 N·m·s/rad. E só desce: dE/dt = θ̇ᵀτ = −K_d ‖θ̇‖² ≤ 0, e as duas curvas do gráfico de potência coincidem."
      en: "Same start, now with τ = −K_d θ̇ and K_d = 2 N·m·s/rad. E only goes down: dE/dt = θ̇ᵀτ = −K_d ‖θ̇‖² ≤ 0, and the two curves of the power plot coincide."
    setup: {q: [0.5, -0.3], qd: [0.0, 0.0], controller: damping, gains: {K_d: 2.0}, friction: false, play: true}
  - id: passivity-slides
    text:
      pt: "C na forma dos slides. No painel de N = Ṁ − 2C a diagonal é 2π₂cθ₂θ̇₂ e −π₂cθ₂θ̇₁, e ‖N + Nᵀ‖ ≠ 0: N não é antissimétrica. No gráfico de passividade θ̇ᵀNθ̇ fica em zero, mas xᵀNx (x fixo, aleatório) não."
      en: "C in the slides' form. In the panel of N = Ṁ − 2C the diagonal is 2π₂cθ₂θ̇₂ and −π₂cθ₂θ̇₁, and ‖N + Nᵀ‖ ≠ 0: N is not skew-symmetric. In the passivity plot θ̇ᵀNθ̇ stays at zero, but xᵀNx (x fixed, random) does not."
    setup: {q: [0.5, -0.3], qd: [1.0, -0.5], c_form: slides, controller: none, play: true}
  - id: passivity-christoffel
    text:
      pt: "O mesmo movimento com C de Christoffel: ‖N + Nᵀ‖ = 0, N = M_Dᵀ − M_D é antissimétrica e agora também xᵀNx fica em zero. O movimento em si não muda: Cθ̇ é o mesmo."
      en: "The same motion with Christoffel's C: ‖N + Nᵀ‖ = 0, N = M_Dᵀ − M_D is skew-symmetric and now xᵀNx stays at zero too. The motion itself does not change: Cθ̇ is the same."
    setup: {q: [0.5, -0.3], qd: [1.0, -0.5], c_form: christoffel, controller: none, play: true}
  - id: mass-matrix
    text:
      pt: "Braço parado com θ₂ = π/2 (elos alinhados): veja os autovalores de M e κ(M) ≈ 46. Leve θ₂ a −π/2 (braço dobrado): κ(M) cai para cerca de 5,6. Os autovalores nunca chegam a zero."
      en: "Arm at rest with θ₂ = π/2 (links aligned): look at the eigenvalues of M and κ(M) ≈ 46. Move θ₂ to −π/2 (arm folded): κ(M) drops to about 5.6. The eigenvalues never reach zero."
    setup: {q: [0.0, 1.5707963267948966], qd: [0.0, 0.0], controller: none, play: false}

exercises:
  - id: n11-slides
    text:
      pt: "No braço 2R (π₂ = 0,6 kg·m²) com C na forma dos slides, calcule a entrada N₁₁ de N = Ṁ − 2C em θ = ({q1}; {q2}) rad e θ̇ = ({qd1}; {qd2}) rad/s. (Ela é xᵀNx com x = (1, 0): se não for zero, N não é antissimétrica.)"
      en: "On the 2R arm (π₂ = 0.6 kg·m²) with C in the slides' form, compute the entry N₁₁ of N = Ṁ − 2C at θ = ({q1}, {q2}) rad and θ̇ = ({qd1}, {qd2}) rad/s. (It is xᵀNx with x = (1, 0): if it is not zero, N is not skew-symmetric.)"
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.2, max: 1.2, digits: 2}
      qd1: {min: -2.0, max: 2.0, digits: 2}
      qd2: {min: 0.3, max: 2.0, digits: 2}
    answer:
      quantity: passivity_matrix
      q: [q1, q2]
      qd: [qd1, qd2]
      form: slides
      entry: [0, 0]
    unit: "kg·m²/s"
    tolerance: {rel: 1.0e-3, abs: 1.0e-5}
    hint:
      pt: "Ṁ = π₂cθ₂θ̇₂ [[2, 1], [1, 0]] e C₁₁ = 0 na forma dos slides, então N₁₁ = Ṁ₁₁ = 2π₂cθ₂θ̇₂."
      en: "Ṁ = π₂cθ₂θ̇₂ [[2, 1], [1, 0]] and C₁₁ = 0 in the slides' form, so N₁₁ = Ṁ₁₁ = 2π₂cθ₂θ̇₂."
    solution:
      pt: "N₁₁ = 2 · 0,6 · cos({q2}) · {qd2} = {answer} kg·m²/s. Com C de Christoffel, C₁₁ = π₂cθ₂θ̇₂ e N₁₁ = 0."
      en: "N₁₁ = 2 · 0.6 · cos({q2}) · {qd2} = {answer} kg·m²/s. With Christoffel's C, C₁₁ = π₂cθ₂θ̇₂ and N₁₁ = 0."

  - id: skew-defect-slides
    text:
      pt: "Calcule ‖N + Nᵀ‖ (norma de Frobenius) para N = Ṁ − 2C com C na forma dos slides, no braço 2R (π₂ = 0,6 kg·m²), em θ = ({q1}; {q2}) rad e θ̇ = ({qd1}; {qd2}) rad/s."
      en: "Compute ‖N + Nᵀ‖ (Frobenius norm) for N = Ṁ − 2C with C in the slides' form, on the 2R arm (π₂ = 0.6 kg·m²), at θ = ({q1}, {q2}) rad and θ̇ = ({qd1}, {qd2}) rad/s."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.2, max: 1.2, digits: 2}
      qd1: {min: -2.0, max: 2.0, digits: 2}
      qd2: {min: -2.0, max: 2.0, digits: 2}
    answer:
      quantity: skew_defect
      q: [q1, q2]
      qd: [qd1, qd2]
      form: slides
    unit: "kg·m²/s"
    tolerance: {rel: 1.0e-3, abs: 1.0e-5}
    hint:
      pt: "N_slides = π₂cθ₂ [[2θ̇₂, −4θ̇₁ − θ̇₂], [2θ̇₁ + 2θ̇₂, −θ̇₁]]. Some com a transposta e tire a raiz da soma dos quadrados das quatro entradas."
      en: "N_slides = π₂cθ₂ [[2θ̇₂, −4θ̇₁ − θ̇₂], [2θ̇₁ + 2θ̇₂, −θ̇₁]]. Add its transpose and take the square root of the sum of the squares of the four entries."
    solution:
      pt: "N + Nᵀ = π₂cθ₂ [[4θ̇₂, θ̇₂ − 2θ̇₁], [θ̇₂ − 2θ̇₁, −2θ̇₁]], logo ‖N + Nᵀ‖ = 0,6 |cos({q2})| √(16 · {qd2}² + 2({qd2} − 2 · {qd1})² + 4 · {qd1}²) = {answer} kg·m²/s. Com Christoffel seria 0."
      en: "N + Nᵀ = π₂cθ₂ [[4θ̇₂, θ̇₂ − 2θ̇₁], [θ̇₂ − 2θ̇₁, −2θ̇₁]], so ‖N + Nᵀ‖ = 0.6 |cos({q2})| √(16 · {qd2}² + 2({qd2} − 2 · {qd1})² + 4 · {qd1}²) = {answer} kg·m²/s. With Christoffel it would be 0."

  - id: injected-power
    text:
      pt: "Num instante, as juntas do braço giram com θ̇ = ({qd1}; {qd2}) rad/s e os motores aplicam τ = ({tau1}; {tau2}) N·m. A que taxa dE/dt a energia total E = K + P está mudando?"
      en: "At one instant the arm's joints turn at θ̇ = ({qd1}, {qd2}) rad/s and the motors apply τ = ({tau1}, {tau2}) N·m. At what rate dE/dt is the total energy E = K + P changing?"
    params:
      qd1: {min: -2.0, max: 2.0, digits: 2}
      qd2: {min: -2.0, max: 2.0, digits: 2}
      tau1: {min: -20.0, max: 20.0, digits: 1}
      tau2: {min: -8.0, max: 8.0, digits: 1}
    answer:
      quantity: power
      qd: [qd1, qd2]
      tau: [tau1, tau2]
    unit: "W"
    tolerance: {rel: 1.0e-3, abs: 1.0e-4}
    hint:
      pt: "Passividade: Ė = θ̇ᵀτ + ½θ̇ᵀ(Ṁ − 2C)θ̇, e o último termo é zero para qualquer C. Não é preciso saber θ."
      en: "Passivity: Ė = θ̇ᵀτ + ½θ̇ᵀ(Ṁ − 2C)θ̇, and the last term is zero for any C. You do not need θ."
    solution:
      pt: "dE/dt = θ̇ᵀτ = {qd1} · {tau1} + {qd2} · {tau2} = {answer} W."
      en: "dE/dt = θ̇ᵀτ = {qd1} · {tau1} + {qd2} · {tau2} = {answer} W."

checks:
  - id: qdNqd-slides
    text:
      pt: "θ̇ᵀ(Ṁ − 2C)θ̇ = 0 com a C dos slides."
      en: "θ̇ᵀ(Ṁ − 2C)θ̇ = 0 with the slides' C."
    a: {quantity: quadratic_form, q: [0.3, 0.8], qd: [1.0, -0.5], form: slides}
    b: {value: 0.0}
    tolerance: 1.0e-12
  - id: qdNqd-christoffel
    text:
      pt: "θ̇ᵀ(Ṁ − 2C)θ̇ = 0 com a C de Christoffel."
      en: "θ̇ᵀ(Ṁ − 2C)θ̇ = 0 with Christoffel's C."
    a: {quantity: quadratic_form, q: [0.3, 0.8], qd: [1.0, -0.5], form: christoffel}
    b: {value: 0.0}
    tolerance: 1.0e-12
  - id: skew-christoffel
    text:
      pt: "Com Christoffel, N é antissimétrica: ‖N + Nᵀ‖ = 0."
      en: "With Christoffel, N is skew-symmetric: ‖N + Nᵀ‖ = 0."
    a: {quantity: skew_defect, q: [0.3, 0.8], qd: [1.0, -0.5], form: christoffel}
    b: {value: 0.0}
    tolerance: 1.0e-12
  - id: xNx-christoffel
    text:
      pt: "Com Christoffel, xᵀNx = 0 também para um x que não é θ̇."
      en: "With Christoffel, xᵀNx = 0 also for an x that is not θ̇."
    a: {quantity: quadratic_form, q: [0.3, 0.8], qd: [1.0, -0.5], form: christoffel, x: [0.7, -1.3]}
    b: {value: 0.0}
    tolerance: 1.0e-12
  - id: skew-defect-slides-closed-form
    text:
      pt: "Com a C dos slides N não é antissimétrica: ‖N + Nᵀ‖ do motor contra a fórmula π₂|cθ₂|√(16θ̇₂² + 2(θ̇₂ − 2θ̇₁)² + 4θ̇₁²) = 1,89268… kg·m²/s."
      en: "With the slides' C, N is not skew-symmetric: the engine's ‖N + Nᵀ‖ against the formula π₂|cθ₂|√(16θ̇₂² + 2(θ̇₂ − 2θ̇₁)² + 4θ̇₁²) = 1.89268… kg·m²/s."
    a: {quantity: skew_defect, q: [0.3, 0.8], qd: [1.0, -0.5], form: slides}
    b: {value: 1.8926842744388839}
    tolerance: 1.0e-12
  - id: kinetic-energy-quadratic-form
    text:
      pt: "A energia cinética somada elo a elo é ½θ̇ᵀMθ̇ (a base da propriedade 1)."
      en: "The kinetic energy summed link by link is ½θ̇ᵀMθ̇ (the basis of property 1)."
    a: {quantity: kinetic_energy, q: [0.3, 0.8], qd: [1.0, -0.5]}
    b: {quantity: kinetic_energy_matrix, q: [0.3, 0.8], qd: [1.0, -0.5]}
    tolerance: 1.0e-12
  - id: energy-flat
    text:
      pt: "τ = 0, sem atrito: E(t) − E(0) fica em zero ao longo de 2 s de simulação (RK4, Δt = 0,5 ms)."
      en: "τ = 0, no friction: E(t) − E(0) stays at zero over 2 s of simulation (RK4, Δt = 0.5 ms)."
    a: {quantity: simulate.energy_drift, q: [0.5, -0.3], qd: [0.0, 0.0], duration: 2.0, dt: 0.0005, method: rk4, controller: none}
    b: {value: 0.0}
    tolerance: 1.0e-6
  - id: energy-damping
    text:
      pt: "τ = −K_d θ̇ (K_d = 2): nenhum passo aumenta E; o maior E_(k+1) − E_k fica em zero ou abaixo (aqui, a menos de 10⁻⁶ J)."
      en: "τ = −K_d θ̇ (K_d = 2): no step increases E; the largest E_(k+1) − E_k stays at or below zero (here, within 10⁻⁶ J)."
    a: {quantity: simulate.energy_rise, q: [0.5, -0.3], qd: [0.0, 0.0], duration: 2.0, dt: 0.0005, method: rk4, controller: damping, gains: {K_d: 2.0}}
    b: {value: 0.0}
    tolerance: 1.0e-6
  - id: identify-noise-free
    text:
      pt: "Linearidade nos parâmetros: mínimos quadrados sobre dados simulados sem ruído recuperam Π = (π₁, …, π₅)."
      en: "Linearity in the parameters: least squares on noise-free simulated data recovers Π = (π₁, …, π₅)."
    a: {quantity: identify.planar_2r, noise: 0.0, duration: 5.0, seed: 1}
    b: {quantity: closed.planar_2r.pi}
    tolerance: 1.0e-8
