id: 16
title: {pt: "Cadeias cinemáticas fechadas", en: "Closed kinematic chains"}
syllabus: 16
slides: [69, 73]
robot: planar_3r_rail
lab:
  q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445]
  qd: [0.0, 0.0, 0.0, 0.0]
  controller: none
  gravity: true
  integrator: rk4
  dt: 0.005
  drift_correction: both
  load: separate
  panels: [closed_chain]
  plots: [constraint, energy]

steps:
  - id: arm-falls
    text:
      pt: "τ = 0 a partir da pose inicial (a simulação começa sozinha): a gravidade derruba o braço, e a mão, presa ao carro, o arrasta pelo trilho. No instante inicial ẍ_c = 2,056 m/s² e f_T = (4,113; −20,22; 4,888) (N, N, N·m), com m_c ẍ_c = 2 kg × 2,056 m/s² = f_Tx. Em 5 s o carro vai e volta entre x_c = 0,40 m e 1,20 m (o braço esticado), e a energia K + P fica em 3,7389 J: o trilho não realiza trabalho."
      en: "τ = 0 from the home pose (the simulation starts by itself): gravity brings the arm down, and the hand, held on the carriage, drags it along the rail. At the first instant ẍ_c = 2.056 m/s² and f_T = (4.113, −20.22, 4.888) (N, N, N·m), with m_c ẍ_c = 2 kg × 2.056 m/s² = f_Tx. Over 5 s the carriage goes back and forth between x_c = 0.40 m and 1.20 m (the arm straight), and the energy K + P stays at 3.7389 J: the rail does no work."
    setup: {q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.0, 0.0, 0.0, 0.0], controller: none, gravity: true, drift_correction: both, load: separate, play: true}
  - id: hold
    text:
      pt: "PD + gravidade: parado na pose inicial, τ = G(θ) = (16,20; 5,069; 1,177; 0) (N·m, N·m, N·m, N) equilibra o braço sozinho, e o sistema [[M, Aᵀ], [A, 0]] dá λ = 0: o trilho não precisa fazer força nenhuma. Toda a força de vínculo do primeiro passo vinha do peso não compensado."
      en: "PD + gravity: at rest at the home pose, τ = G(θ) = (16.20, 5.069, 1.177, 0) (N·m, N·m, N·m, N) balances the arm on its own, and the system [[M, Aᵀ], [A, 0]] gives λ = 0: the rail need not push at all. All the constraint force of the first step came from the uncompensated weight."
    setup: {q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.0, 0.0, 0.0, 0.0], controller: pd_gravity, gains: {K_p: 30.0, K_d: 6.0}, gravity: true, drift_correction: both, load: separate, play: true}
  - id: push-carriage
    text:
      pt: "Controlador manual: ponha τ_c = 5 N na junta do carro (as juntas do braço em 0) e rode. No instante inicial ẍ_c = 3,361 m/s² (contra 2,056 sem o empurrão) e f_Tx = 1,722 N: agora o carro obedece a m_c ẍ_c = τ_c + f_Tx = 5 + 1,722 = 6,722 N."
      en: "Manual controller: set τ_c = 5 N on the carriage joint (the arm's joints at 0) and run. At the first instant ẍ_c = 3.361 m/s² (against 2.056 without the push) and f_Tx = 1.722 N: now the carriage obeys m_c ẍ_c = τ_c + f_Tx = 5 + 1.722 = 6.722 N."
    setup: {q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.0, 0.0, 0.0, 0.0], controller: manual, gravity: true, drift_correction: both, load: separate, play: false}
  - id: no-correction
    text:
      pt: "Correção de deriva desligada (none): só ẍ do vínculo é imposto, e o erro de integração se acumula. No gráfico de vínculo, |φ| cresce sem parar: com RK4 e Δt = 5 ms, chega a 5,5·10⁻⁵ m em 5 s. Parece pouco, mas não para de crescer."
      en: "Drift correction off (none): only the constraint's acceleration is imposed, and the integration error piles up. In the constraint plot, |φ| keeps growing: with RK4 and Δt = 5 ms it reaches 5.5·10⁻⁵ m in 5 s. It looks small, but it never stops growing."
    setup: {q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.0, 0.0, 0.0, 0.0], controller: none, gravity: true, drift_correction: none, load: separate, play: false}
  - id: baumgarte
    text:
      pt: "Só Baumgarte (α = β = 10 s⁻¹): φ̈ + 2αφ̇ + β²φ = 0 puxa o vínculo de volta, e |φ| fica abaixo de 1,9·10⁻⁷ m em 5 s. Troque para projection ou both: a cada atualização do laboratório (1/30 s) o estado volta a φ = 0, Aθ̇ = 0, e |φ| cai ao arredondamento (10⁻¹³ m)."
      en: "Baumgarte only (α = β = 10 s⁻¹): φ̈ + 2αφ̇ + β²φ = 0 pulls the constraint back, and |φ| stays below 1.9·10⁻⁷ m over 5 s. Switch to projection or both: at every update of the lab (1/30 s) the state goes back to φ = 0, Aθ̇ = 0, and |φ| drops to rounding (10⁻¹³ m)."
    setup: {q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.0, 0.0, 0.0, 0.0], controller: none, gravity: true, drift_correction: baumgarte, load: separate, play: false}
  - id: load-in-arm
    text:
      pt: "Carga como parte do braço (load: arm): a massa do carro vai para a ponta do braço e o trilho liso não empurra ao longo de x, então f_Tx = 0 (Aᵀf_T = 0). O movimento é o mesmo do primeiro passo (ẍ_c = 2,056 m/s² no início), e f_Ty = −20,22 N e τ_T = 4,888 N·m não mudam."
      en: "Load as part of the arm (load: arm): the carriage's mass goes to the arm's tip and the smooth rail does not push along x, so f_Tx = 0 (Aᵀf_T = 0). The motion is the same as in the first step (ẍ_c = 2.056 m/s² at the start), and f_Ty = −20.22 N and τ_T = 4.888 N·m do not change."
    setup: {q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.0, 0.0, 0.0, 0.0], controller: none, gravity: true, drift_correction: both, load: arm, play: false}

exercises:
  - id: lambda
    text:
      pt: "O mecanismo braço 3R + carro (m_c = 2 kg) está parado na pose inicial, θ = (0,6; −1,383556; 0,783556) rad, x_c = 0,996031 m, com gravidade. Os motores do braço aplicam τ = ({tau1}; {tau2}; {tau3}) N·m e o carro não é empurrado. Calcule λ, o esforço que o carro exerce sobre a mão (f_x, f_y, τ_z)."
      en: "The 3R arm + carriage mechanism (m_c = 2 kg) is at rest at the home pose, θ = (0.6, −1.383556, 0.783556) rad, x_c = 0.996031 m, with gravity. The arm's motors apply τ = ({tau1}, {tau2}, {tau3}) N·m and the carriage is not pushed. Compute λ, the wrench the carriage exerts on the hand (f_x, f_y, τ_z)."
    params:
      tau1: {min: -5.0, max: 5.0, digits: 2}
      tau2: {min: -3.0, max: 3.0, digits: 2}
      tau3: {min: -1.0, max: 1.0, digits: 2}
    answer:
      quantity: closed_chain.wrench
      q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445]
      qd: [0.0, 0.0, 0.0, 0.0]
      tau: [tau1, tau2, tau3, 0.0]
    unit: "N, N, N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "Em repouso Cθ̇ = 0 e Ȧθ̇ = 0. Resolva [[M, Aᵀ], [A, 0]] [θ̈; −λ] = [τ − G; 0] com a árvore de 4 juntas, ou use os slides (carga separada) e λ = −f_T. Nesta pose G = (16,2017; 5,0689; 1,1772; 0)."
      en: "At rest Cθ̇ = 0 and Ȧθ̇ = 0. Solve [[M, Aᵀ], [A, 0]] [θ̈; −λ] = [τ − G; 0] with the 4-joint tree, or use the slides (load separate) and λ = −f_T. At this pose G = (16.2017, 5.0689, 1.1772, 0)."
    solution:
      pt: "Com τ = ({tau1}; {tau2}; {tau3}; 0): λ = {answer} (N, N, N·m); o esforço do braço sobre a carga é f_T = −λ."
      en: "With τ = ({tau1}, {tau2}, {tau3}, 0): λ = {answer} (N, N, N·m); the arm's wrench on the load is f_T = −λ."

  - id: carriage-acceleration
    text:
      pt: "Mesmo mecanismo, parado na pose inicial, com gravidade. A junta 1 aplica τ₁ = {tau1} N·m, as outras juntas do braço 0, e uma força τ_c = {tauc} N empurra o carro ao longo do trilho. Calcule a aceleração do carro ẍ_c."
      en: "Same mechanism, at rest at the home pose, with gravity. Joint 1 applies τ₁ = {tau1} N·m, the arm's other joints 0, and a force τ_c = {tauc} N pushes the carriage along the rail. Compute the carriage's acceleration ẍ_c."
    params:
      tau1: {min: -5.0, max: 5.0, digits: 2}
      tauc: {min: -10.0, max: 10.0, digits: 1}
    answer:
      quantity: closed_chain.carriage_acceleration
      q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445]
      qd: [0.0, 0.0, 0.0, 0.0]
      tau: [tau1, 0.0, 0.0, tauc]
    unit: "m/s²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "Carga separada (slide 73) com o empurrão na primeira linha: [[m_c, −Aᵀ], [A, JM⁻¹Jᵀ]] [α_c; f_T] = [τ_c; JM⁻¹(τ − G)] em repouso. Sem empurrão nem torque, ẍ_c = 2,056 m/s²."
      en: "Load separate (slide 73) with the push in the first row: [[m_c, −Aᵀ], [A, JM⁻¹Jᵀ]] [α_c; f_T] = [τ_c; JM⁻¹(τ − G)] at rest. With no push and no torque, ẍ_c = 2.056 m/s²."
    solution:
      pt: "Resolvendo o sistema com τ = ({tau1}; 0; 0) N·m e τ_c = {tauc} N: ẍ_c = {answer} m/s²."
      en: "Solving the system with τ = ({tau1}, 0, 0) N·m and τ_c = {tauc} N: ẍ_c = {answer} m/s²."

  - id: carriage-force
    text:
      pt: "Mesmo mecanismo, parado na pose inicial, com gravidade, carga separada e o carro sem empurrão. O braço aplica τ = ({tau1}; {tau2}; {tau3}) N·m. Calcule a força f_Tx = m_c ẍ_T com que a mão empurra o carro ao longo do trilho."
      en: "Same mechanism, at rest at the home pose, with gravity, load separate and the carriage not pushed. The arm applies τ = ({tau1}, {tau2}, {tau3}) N·m. Compute the force f_Tx = m_c ẍ_T with which the hand pushes the carriage along the rail."
    params:
      tau1: {min: -5.0, max: 5.0, digits: 2}
      tau2: {min: -3.0, max: 3.0, digits: 2}
      tau3: {min: -1.0, max: 1.0, digits: 2}
    answer:
      quantity: closed_chain.slides_system
      q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445]
      qd: [0.0, 0.0, 0.0, 0.0]
      tau: [tau1, tau2, tau3, 0.0]
      load: separate
      entry: [1]
    unit: "N"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "Slide 73: [[m_c, −Aᵀ], [A, JM⁻¹Jᵀ]] [α_c; f_T] = [0; JM⁻¹(τ − G)] em repouso; f_Tx = m_c α_c. Com τ = 0, f_Tx = 4,113 N."
      en: "Slide 73: [[m_c, −Aᵀ], [A, JM⁻¹Jᵀ]] [α_c; f_T] = [0; JM⁻¹(τ − G)] at rest; f_Tx = m_c α_c. With τ = 0, f_Tx = 4.113 N."
    solution:
      pt: "Resolvendo o sistema com τ = ({tau1}; {tau2}; {tau3}) N·m: f_Tx = {answer} N (= 2 kg × ẍ_c)."
      en: "Solving the system with τ = ({tau1}, {tau2}, {tau3}) N·m: f_Tx = {answer} N (= 2 kg × ẍ_c)."

checks:
  - id: wrench-two-routes
    text:
      pt: "λ pelo sistema da árvore [[M, Aᵀ], [A, 0]] = (AM⁻¹Aᵀ)⁻¹(−Ȧθ̇ − Aθ̈_livre) com θ̈_livre pela ABA, em θ̇ = (0,5; 0; 0; 0) rad/s (projetado em Aθ̇ = 0) e τ = (2; 1; 0,5; 3)."
      en: "λ by the tree system [[M, Aᵀ], [A, 0]] = (AM⁻¹Aᵀ)⁻¹(−Ȧθ̇ − Aθ̈_free) with θ̈_free by the ABA, at θ̇ = (0.5, 0, 0, 0) rad/s (projected onto Aθ̇ = 0) and τ = (2, 1, 0.5, 3)."
    a: {quantity: closed_chain.wrench, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.5, 0.0, 0.0, 0.0], tau: [2.0, 1.0, 0.5, 3.0]}
    b: {quantity: closed_chain.wrench_free_route, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.5, 0.0, 0.0, 0.0], tau: [2.0, 1.0, 0.5, 3.0]}
    tolerance: 1.0e-10
  - id: slides-f-T-vs-tree
    text:
      pt: "O sistema do slide 73 (carga separada, M e J do braço 3R, A = (1; 0; 0)) dá o mesmo f_T que a árvore, f_T = −λ (o braço empurra a carga com o oposto do que o carro faz nele), em movimento e com τ = (2; 1; 0,5; 3)."
      en: "Slide 73's system (load separate, M and J of the 3R arm, A = (1, 0, 0)) gives the same f_T as the tree, f_T = −λ (the arm pushes the load with the opposite of what the carriage does to it), in motion and with τ = (2, 1, 0.5, 3)."
    a: {quantity: closed_chain.slides_f_T, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.5, 0.0, 0.0, 0.0], tau: [2.0, 1.0, 0.5, 3.0], load: separate}
    b: {quantity: closed_chain.f_T_tree, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.5, 0.0, 0.0, 0.0], tau: [2.0, 1.0, 0.5, 3.0]}
    tolerance: 1.0e-9
  - id: carriage-two-routes
    text:
      pt: "α_c do sistema dos slides (carga separada) = ẍ_c da árvore de 4 juntas, com o braço em movimento, θ̇ = (0,5; 0; 0; 0) rad/s projetado."
      en: "α_c from the slides' system (load separate) = ẍ_c of the 4-joint tree, with the arm moving, θ̇ = (0.5, 0, 0, 0) rad/s projected."
    a: {quantity: closed_chain.slides_system, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.5, 0.0, 0.0, 0.0], tau: [2.0, 1.0, 0.5, 3.0], load: separate, entry: [0]}
    b: {quantity: closed_chain.carriage_acceleration, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.5, 0.0, 0.0, 0.0], tau: [2.0, 1.0, 0.5, 3.0]}
    tolerance: 1.0e-10
  - id: same-motion
    text:
      pt: "Carga no braço ou separada: o mesmo α_c (slide 72 = slide 73)."
      en: "Load in the arm or separate: the same α_c (slide 72 = slide 73)."
    a: {quantity: closed_chain.slides_system, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.5, 0.0, 0.0, 0.0], tau: [2.0, 1.0, 0.5, 3.0], load: arm, entry: [0]}
    b: {quantity: closed_chain.slides_system, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.5, 0.0, 0.0, 0.0], tau: [2.0, 1.0, 0.5, 3.0], load: separate, entry: [0]}
    tolerance: 1.0e-10
  - id: load-in-arm-no-fx
    text:
      pt: "Com a carga no braço, Aᵀf_T = f_Tx = 0."
      en: "With the load in the arm, Aᵀf_T = f_Tx = 0."
    a: {quantity: closed_chain.slides_system, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.5, 0.0, 0.0, 0.0], tau: [2.0, 1.0, 0.5, 3.0], load: arm, entry: [1]}
    b: {value: 0.0}
    tolerance: 1.0e-12
  - id: drift-projection
    text:
      pt: "Com projeção (e Baumgarte), max |φ| ao longo de 2 s de queda livre (τ = 0, RK4, Δt = 5 ms) fica no arredondamento."
      en: "With projection (and Baumgarte), max |φ| over 2 s of free fall (τ = 0, RK4, Δt = 5 ms) stays at rounding level."
    a: {quantity: closed_chain.drift, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.0, 0.0, 0.0, 0.0], tau: [0.0, 0.0, 0.0, 0.0], duration: 2.0, dt: 0.005, project: true}
    b: {value: 0.0}
    tolerance: 1.0e-6
  - id: drift-baumgarte
    text:
      pt: "Só com Baumgarte (α = β = 10 s⁻¹, sem projeção), max |φ| em 2 s continua abaixo de 10⁻⁶ m (1,9·10⁻⁷ m)."
      en: "With Baumgarte only (α = β = 10 s⁻¹, no projection), max |φ| over 2 s still stays below 10⁻⁶ m (1.9·10⁻⁷ m)."
    a: {quantity: closed_chain.drift, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.0, 0.0, 0.0, 0.0], tau: [0.0, 0.0, 0.0, 0.0], duration: 2.0, dt: 0.005, project: false}
    b: {value: 0.0}
    tolerance: 1.0e-6
  - id: energy-balance
    text:
      pt: "Balanço de energia com o carro empurrado (τ_c = 3 N): E(t) − E(0) = ∫θ̇ᵀτ dt ao longo de 2 s, o trilho não faz trabalho (tolerância de integração, 10⁻⁴ J)."
      en: "Energy balance with the carriage pushed (τ_c = 3 N): E(t) − E(0) = ∫θ̇ᵀτ dt over 2 s, the rail does no work (integration tolerance, 10⁻⁴ J)."
    a: {quantity: closed_chain.energy_balance, q: [0.6, -1.383556163545991, 0.783556163545991, 0.9960310360318445], qd: [0.0, 0.0, 0.0, 0.0], tau: [0.0, 0.0, 0.0, 3.0], duration: 2.0, dt: 0.005, project: true}
    b: {value: 0.0}
    tolerance: 1.0e-4
