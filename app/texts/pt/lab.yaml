# Textos do laboratório (português do Brasil). Chave: texto; {campos} iguais aos do inglês.
folder_lesson: Aula
lesson_choose: Aula
lesson_none: — nenhuma —
lesson_intro: 'Escolha uma aula: o texto aparece aqui e o laboratório se prepara para ela.'
lesson_slides: 'Segue os slides {first}–{last} (seção {section} do programa) · robô: {robot}'
lesson_open_lab: Preparar o laboratório para esta aula
lesson_symbolic: O modelo de {robot} deduzido simbolicamente (sympy, pelas equações de Lagrange)
lesson_steps: Passos guiados
lesson_step: 'Passo {k}: preparar'
lesson_progress: 'Passos feitos: {done} de {total}'
lesson_exercises: Exercícios
lesson_student: 'Sua identificação (ex.: DRE)'
lesson_student_hint: 'Os números dos exercícios dependem dela: colegas recebem números diferentes, e os
  seus são sempre os mesmos.'
lesson_need_student: Digite sua identificação acima para receber os seus números.
lesson_answer: Resposta {k} [{unit}]
lesson_answer_hint: Um número (0,5 ou 0.5), um vetor [a, b] ou uma matriz a b; c d.
lesson_check: Verificar {k}
lesson_show_solution: Mostrar a solução {k}
lesson_right: ✓ Correto (tolerância {tol}).
lesson_wrong: '✗ Ainda não. Dica: {hint}'
lesson_unreadable: 'Não consegui ler a resposta: {reason}'
lesson_solution: 'Solução: {solution} (resposta: {answer} {unit})'
lesson_setup_done: 'Laboratório preparado: {what}'
lesson_broken: 'Algumas aulas não puderam ser carregadas (o arquivo e o campo estão indicados):'
lab_title: Dinâmica Lab
intro: 'Mova as juntas, edite as inércias e veja M(θ), C(θ, θ̇), G(θ) e Ṁ − 2C ao vivo. Esta aba é só
  sua: nada do que você muda aparece para os colegas.'
language: Idioma
robot: Robô
robot_hint: Trocar de robô recomeça na pose inicial, sem as edições de inércia.
folder_view: Cena
show_frames: Referenciais dos elos
show_ee: Elipsoide de inércia do efetuador (M̄)
show_ee_hint: 'Espaço operacional (aula 15): semi-eixos ∝ √(massa efetiva) nas direções de Λ_v⁻¹ = J_v
  M⁻¹ J_vᵀ, na origem do efetuador.'
ee_masses: 'Massas efetivas no efetuador: {masses} kg · κ(J) = {cond}'
ee_singular: '⚠ Perto de uma singularidade: κ(J) = {cond}; M̄ cresce sem limite numa direção.'
ee_unavailable: 'Só para braços não redundantes (planares, ou com 6 juntas): {reason}'
show_frames_hint: Referencial i de cada elo, sobre o eixo da junta i (x vermelho, y verde, z azul).
show_inertia: CoM e elipsoides de inércia
show_inertia_hint: 'Esfera: centro de massa C_i. Elipsoide: o sólido homogêneo de mesma massa e mesmos
  momentos principais, alinhado com os eixos principais.'
view_planar: 'Braço planar: a câmera olha perpendicularmente ao plano do movimento.'
view_spatial: 'Braço espacial: arraste para girar a câmera livremente.'
model_warnings: Avisos do modelo (em inglês)
folder_joints: Juntas
theta_label: θ{i} {joint} [{unit}]
theta_hint: Posição da junta {joint}, entre {lower} e {upper} {unit}.
theta_dot_label: θ̇{i} {joint} [{unit}/s]
theta_dot_hint: 'Velocidade da junta {joint}: entra em C(θ, θ̇), Ṁ e N.'
home: Pose inicial
pose: Pose “{name}”
zero_velocity: Zerar θ̇
folder_matrices: Matrizes ao vivo
c_form: Forma de C
c_form_hint: As duas formas dão o mesmo C θ̇; só com Christoffel N = Ṁ − 2C é antissimétrica.
form_slides: 'slides: M_D − ½ M_Dᵀ'
form_christoffel: Christoffel
state_line: No estado θ = {q}, θ̇ = {qd} (unidades SI).
M_title: Matriz de massa M(θ)
M_units: 'M_ij em {units}; cor: vermelho > 0, azul < 0, intensidade ∝ |M_ij| / max |M|.'
eigenvalues: Autovalores de M
condition: Número de condição κ(M) = λ_max / λ_min
C_title: Matriz de Coriolis e centrífuga C(θ, θ̇)
C_units: 'C_ij em {units} (forma: {form}); C θ̇ em {torque}.'
G_title: Vetor de gravidade G(θ)
G_units: G_i em {torque}.
N_title: N = Ṁ − 2C
N_units: N_ij em {units}. ‖N + Nᵀ‖ = {skew} (zero quando N é antissimétrica); θ̇ᵀ N θ̇ = {power} W (sempre
  zero).
units_M_revolute: kg·m²
units_M_mixed: kg·m² (rotativa–rotativa), kg·m (rotativa–prismática), kg (prismática–prismática)
units_C_revolute: kg·m²/s = N·m·s
units_C_mixed: unidades de M por segundo
units_torque_revolute: N·m
units_torque_mixed: N·m (juntas rotativas) ou N (prismáticas)
singular: M singular
folder_inertia: Editor de inércia
link: Elo
mass: Massa m [kg]
com: r_c [m]
com_hint: 'Centro de massa: de O_i até C_i, nos eixos do referencial i.'
shape: I_c a partir de
shape_hint: Sólidos homogêneos em torno de C_i, arestas/eixo ao longo dos eixos do referencial i.
shape_keep: manter o tensor atual
shape_box: caixa l × w × h
shape_cylinder: cilindro r × h (eixo z)
shape_sphere: esfera de raio r
shape_rod: barra fina de comprimento l (eixo z)
shape_tensor: tensor digitado
rod_length: Comprimento l [m]
shape_rpy: Orientação (roll, pitch, yaw) [°]
shape_rpy_hint: 'Eixos do sólido em relação aos do referencial i: R = Rz(yaw) Ry(pitch) Rx(roll); I_c
  = R I_sólido Rᵀ. O sólido é desenhado, translúcido, centrado em C_i.'
box_size: l × w × h [m]
box_size_hint: Arestas ao longo de x, y, z do referencial i.
radius: Raio r [m]
height: Altura h [m]
tensor_diag: Ixx, Iyy, Izz [kg·m²]
tensor_products: Ixy, Ixz, Iyz [kg·m²]
tensor_hint: I_c em torno de C_i, eixos do referencial i (produtos com o sinal do URDF).
apply: Aplicar
reset_link: Restaurar este elo
reset_all: Restaurar todos os elos
edit_ok: 'Elo {link} atualizado: M, C, G, N e a cena já usam os novos valores (só nesta aba).'
reset_link_ok: Elo {link} restaurado aos valores do arquivo do robô.
reset_all_ok: Todos os elos restaurados aos valores do arquivo do robô.
refused: '**Recusado** — o valor anterior foi mantido. Motivo (do motor de dinâmica): {reason}'
info_title: Elo {link} agora
info_mass: m = {mass} kg
info_com: r_c = {com} m (de O_i até C_i, eixos do referencial i)
info_Ic: I_c em torno de C_i, eixos do referencial i [kg·m²]
info_Ii: 'I^i em torno de O_i, eixos do referencial i [kg·m²]: I^i = I_c + m(‖r_c‖² 𝓘 − r_c r_cᵀ)'
info_principal: 'Momentos principais de I_c: {moments} kg·m²; eixos principais (colunas, eixos do referencial
  i):'
info_triangle: 'Atenção: estes momentos violam a desigualdade triangular (I1 + I2 < I3): nenhum corpo
  real os tem.'
folder_sim: Simulação
play: ▶ Iniciar
pause: ‖ Pausar
step: ▶| Um passo Δt
reset_sim: ⟲ Voltar ao início
sim_help: 'Durante a simulação os sliders seguem θ. Arrastar um slider **segura** aquela junta: θᵢ vai
  para o valor do slider, θ̇ᵢ = 0, e a simulação continua dali; um θ̇ digitado dá um empurrão. Controlador,
  física e inércias valem na hora. “Voltar ao início” devolve a pose em que a simulação começou (t = 0);
  mudar a pose com a simulação pausada começa uma nova.'
sim_running: ▶ rodando · t = {t} s
sim_paused: ‖ pausada · t = {t} s
lab_waiting: 'Preparando o seu laboratório… (a turma está chegando: {position}º na fila)'
sim_slow: '⏱ tempo real ×{factor} — passo menor que o laboratório consegue: Δt = {dt} s pede mais contas
  do que a sua parte do motor permite, então a sua simulação anda mais devagar que o relógio (só a sua).
  Aumente Δt ou diminua a escala de tempo.'
sim_stopped: ‖ parada · pressione Iniciar ou Um passo
beyond_limits: '⚠ {joints} além dos limites da junta: o controle deslizante mostra o limite; a simulação
  não impõe limites (as equações do curso não têm batentes).'
sim_message: '**Simulação pausada** — {message}'
time_scale: Escala de tempo
time_scale_hint: Segundos simulados por segundo real (1 = tempo real).
integrator: Integrador
integrator_semi_implicit_euler: Euler semi-implícito (1ª ordem, simplético)
integrator_rk4: Runge–Kutta 4 (4ª ordem)
dt: Passo Δt [s]
dt_hint: Passo de integração, de 0,0001 a 0,05 s.
fd_method: Dinâmica direta θ̈ =
fd_aba: ABA (corpos articulados, O(n))
fd_mass_matrix: M⁻¹(τ − Cθ̇ − Fθ̇ − G) (matriz de massa)
controller: Controlador
controller_none: 'nenhum: τ = 0'
controller_damping: 'amortecimento: τ = −K_d θ̇'
controller_pd_gravity: 'PD + gravidade: τ = K_p e − K_d θ̇ + Ĝ(θ)'
controller_computed_torque: 'torque calculado: seguir uma senoide'
controller_manual: torque manual (sliders)
controller_hint: e = θ_d − θ. Ĝ e o modelo do torque calculado são os do controlador (veja o erro de modelo).
K_d_damping: K_d [N·m·s/rad]
K_p_pd: K_p [N·m/rad]
K_d_pd: K_d [N·m·s/rad]
K_p_ct: K_p [1/s²]
K_d_ct: K_d [1/s]
gains_ct_hint: 'τ = M̂(θ)(θ̈_d + K_d ė + K_p e) + Ĉθ̇ + F̂θ̇ + Ĝ: com o modelo certo, ë + K_d ė + K_p
  e = 0.'
setpoint: Referência θ_d
setpoint_start: a pose do início (os sliders ao dar Iniciar)
setpoint_home: a pose inicial do robô (home)
amplitude: Amplitude A [rad ou m]
frequency: Frequência f [Hz]
trajectory_hint: θ_d(t) = θ_início + A sen(2π f t), em todas as juntas.
per_joint: A e f por junta
amplitude_i: A{i} {joint} [{unit}]
frequency_i: f{i} {joint} [Hz]
model_error: 'Erro de modelo: massa do último elo [%]'
model_error_hint: O controlador usa m̂ = m (1 + x/100) para o elo {link}; o robô simulado não muda.
tau_i: τ{i} {joint} [{unit}]
folder_physics: Física
gravity: Gravidade g
friction: Atrito viscoso F θ̇ (do robô)
rotor: Inércia do rotor I_m N² (do robô)
physics_hint: 'Desligado: g = 0, F = 0 ou I_m = 0 neste braço (painéis e simulação).'
force_on: Força no efetuador f_ext
force: f_ext [N] (eixos do mundo)
force_hint: 'A força que o efetuador exerce sobre o ambiente (a seta): τ = Mθ̈ + Cθ̇ + Fθ̇ + G + Jᵀf_ext;
  o ambiente empurra o braço com −f_ext.'
split_title: Decomposição do torque
split_tau: τ (controlador)
split_ext: −Jᵀf_ext
split_Mqdd: M θ̈
split_Cqd: C θ̇
split_G: G
split_Fqd: F θ̇
split_note: 'Em {torque}: τ − Jᵀf_ext = Mθ̈ + Cθ̇ + G + Fθ̇, θ̈ pela ABA (resíduo {residual}).'
split_waiting: A decomposição do torque aparece na próxima atualização da simulação.
folder_plots: Gráficos ao vivo
plots_intro: 'Eixo x: tempo simulado t [s], janela dos últimos {window} s.'
plot_theta: Posições θ(t)
plot_energy: Energia [J]
plot_power: Potência [W]
plot_passivity: Passividade de N = Ṁ − 2C [W]
series_theta: θ{i}
series_theta_ref: θd{i}
series_K: K (cinética)
series_P: P (potencial)
series_E: E = K + P
series_power: θ̇ᵀτ injetada
series_power_friction: θ̇ᵀτ − θ̇ᵀFθ̇
series_dEdt: dE/dt (diferença finita)
series_qdNqd: θ̇ᵀNθ̇
series_xNx: xᵀNx (x fixo, aleatório)
drift: 'Deriva de E: E(t) − E({t0} s) = {drift} J; máx |ΔE| = {max} J.'
drift_none: 'Deriva de E: —'
energy_note: Com τ = 0 e sem atrito, E deve ficar constante (a deriva mede o erro do integrador); com
  τ = −K_d θ̇, E só pode diminuir. A deriva conta desde a última mudança sua.
power_note: dE/dt entre duas atualizações deve igualar θ̇ᵀτ − θ̇ᵀFθ̇ (com f_ext, τ inclui −Jᵀf_ext).
passivity_note: 'C na forma {form}: θ̇ᵀNθ̇ = 0 sempre; xᵀNx = 0 para todo x só com Christoffel.'
plot_tracking: Erro de rastreamento θd − θ por junta [rad, m]
series_tracking: e{i} = θd{i} − θ{i}
tracking_note: Só com um controlador que segue uma referência (PD + gravidade, torque calculado). Com
  o modelo certo o torque calculado dá θ̈ = v e o erro fica no nível do integrador; com erro de modelo,
  não.
plot_constraint: Esforço de vínculo f_T (braço sobre a carga) [N, N·m]
series_fT_x: f_Tx [N]
series_fT_y: f_Ty [N]
series_tau_T: τ_T [N·m]
constraint_note: 'f_T dos sistemas dos slides 72–73 (f_T = −λ, λ o esforço do carro sobre o braço). Carga
  no braço: Aᵀf_T = 0, f_Tx = 0; carga separada: f_Tx = m_c ẍ_T.'
plot_phi: Deriva do vínculo máx |φ| [m, rad] (escala log)
series_phi: máx |φ|
phi_note: φ = (x_T − x_c, y_T, θ_T). Sem correção o integrador deixa φ crescer; Baumgarte (α = β = 10
  s⁻¹) puxa φ de volta, a projeção o leva a 0 ao fim de cada atualização (1/30 s).
drift_correction: Correção da deriva do vínculo
drift_correction_hint: Como a simulação mantém φ(θ) = 0 (cadeia fechada, aula 16).
drift_correction_both: Baumgarte + projeção
drift_correction_baumgarte: Baumgarte (α = β = 10 s⁻¹)
drift_correction_projection: Projeção em φ = 0
drift_correction_none: Nenhuma
load: Carga (carro) em f_T
load_hint: Só muda como f_T é contado (slides 72–73); o movimento é o mesmo.
load_separate: Corpo separado m_c
load_arm: Parte do braço
folder_recursion: Recursão
rnea_folder: Newton–Euler recursivo, passo a passo
rnea_intro: 'Congela o estado atual (θ, θ̇ e θ̈ = ABA com o τ da simulação, 0 sem controlador) e percorre
  a varredura para frente (elo 1 … n: V_i, α_i) e a para trás (elo n … 1: f_i, τ_i). Setas no ponto O_i
  — para frente: v azul, ω roxa, v̇ verde, ω̇ laranja; para trás: F vermelha, T marrom —, cada uma em
  escala com a maior do seu tipo ao longo da cadeia.'
rnea_prev: ◀ Passo anterior
rnea_next: Próximo passo ▶
rnea_restart: Recomeçar no estado atual
rnea_waiting: Clique em “Próximo passo ▶” para começar no estado atual.
rnea_where_forward: '**Varredura para frente, elo {i} de {n}** (passo {k} de {total})'
rnea_where_backward: '**Varredura para trás, elo {i} de {n}** (passo {k} de {total})'
rnea_state: 'Estado congelado: θ = {q}, θ̇ = {qd}, θ̈ = {qdd}'
rnea_axes: Eixos do mundo, no ponto O_i (origem do sistema do elo i); f_i é o esforço que o elo i − 1
  aplica no elo i pela junta i.
rnea_forward: Para frente (i = 1 … n)
rnea_backward: Para trás (i = n … 1), f_{n+1} = f_ext
rnea_gravity_note: 'Gravidade: α₀ = [−g; 0] (a base acelerando para cima); os slides escrevem [g; 0],
  com o sinal trocado.'
analysis_live: Atualizar os painéis abaixo durante a simulação (1 vez por segundo)
analysis_live_hint: Parado, eles sempre acompanham o estado; rodando, só com esta opção (custam CPU do
  servidor).
closed_folder: Cadeia fechada (trilho)
closed_intro: 'φ: quanto o laço está aberto; φ̇ = Aθ̇; λ: esforço do carro sobre o braço (árvore, [[M,
  Aᵀ], [A, 0]]); f_T: esforço do braço sobre a carga pelos sistemas dos slides 72–73 (com carga separada
  f_T = −λ).'
closed_head: <tr><th>vínculo</th><th>φ</th><th>φ̇</th><th></th><th>λ</th><th>f_T</th></tr>
closed_settings: 'Correção: {correction}; carga: {load} (pasta Física).'
ee_not_square: 'Elipsoide indisponível: a tarefa do efetuador tem {m} coordenadas e o robô {n} juntas;
  J precisa ser quadrada (braço não redundante: planar 3R ou 6 juntas).'
uses_folder: Usos da recursão (slide 61)
uses_intro: 'O Newton–Euler com as entradas do slide 61, ao lado do cálculo direto, no estado atual: G
  com θ̇ = θ̈ = 0; Jᵀv com f_ext = v e α₀ = θ̇ = θ̈ = 0; J q e J̇ q pela varredura para frente com θ̇
  = q (aqui q = o θ̇ atual do braço) e α₀ = θ̈ = 0.'
uses_bad_wrench: o esforço v precisa de números finitos (N, N·m)
uses_force: 'v: força F [N]'
uses_moment: 'v: momento T [N·m]'
uses_head: <tr><th></th><th>pela recursão</th><th>direto</th><th>máx |dif.|</th></tr>
uses_G: G(θ) (Lagrange)
uses_JT_v: Jᵀv (J geométrico)
uses_J_x: J θ̇ = [v; ω]
uses_Jdot_x: J̇ θ̇ = [v̇; ω̇]
uses_units: G, Jᵀv em N·m (N nas prismáticas); J θ̇ em m/s e rad/s; J̇ θ̇ em m/s² e rad/s²; eixos do mundo,
  na origem do efetuador.
folder_cost: Custo
cost_intro: 'Aulas 11 e 14: operações contadas numa execução instrumentada (cadeias seriais rotacionais
  aleatórias) e tempo medido por chamada do motor.'
cost_button: Contar operações n = 1…12
cost_hint: Leva cerca de 1 s; roda em segundo plano.
cost_idle: Aperte o botão para contar.
cost_running: Contando… {percent} %
cost_done: 'Pronto: n = 1…12 em {seconds} s.'
cost_failed: 'A contagem falhou: {reason}'
plot_mul: Multiplicações por chamada × n
plot_time: Tempo por chamada [µs] × n
series_rnea_mul: NE recursivo (contado)
series_lagrange_mul: Lagrange (contado)
series_slide_ne: 'slide 56: 150n − 48'
series_slide_lagrange: 'slide 56: Lagrange 66.271 (n = 6)'
series_t_rnea: RNEA τ [µs]
series_t_lagrange: Lagrange M, C, G [µs]
series_t_aba: ABA θ̈ [µs]
series_t_mm: M⁻¹(τ − …) θ̈ [µs]
cost_table_title: 'n = 6: contado aqui × slide 56'
cost_col_here: aqui
cost_col_slide: slide 56
cost_row_rnea_mul: NE recursivo, mult.
cost_row_rnea_add: NE recursivo, adições
cost_row_lagrange_mul: Lagrange, mult.
cost_row_lagrange_add: Lagrange, adições
cost_fit_linear: '{what}: primeiras diferenças constantes ⇒ exatamente {a}n {sign} {b}'
cost_fit_quartic: '{what}: quartas diferenças constantes = {d} ⇒ termo líder {lead} n⁴'
cost_fit_none: '{what}: as diferenças não são constantes (nenhum polinômio de grau ≤ 4 exato)'
what_rnea_mul: NE recursivo, multiplicações
what_rnea_add: NE recursivo, adições
what_lagrange_mul: Lagrange, multiplicações
what_lagrange_add: Lagrange, adições
cost_time_n6: 'Tempo medido em n = 6 (melhor de 5): RNEA {rnea} µs, Lagrange {lagrange} µs, ABA {aba}
  µs, M⁻¹ {mm} µs.'
cost_note: 'As contagens diferem do slide (robôs gerais, cinemática incluída, forma na origem da base),
  mas a forma é a mesma: linear contra n⁴.'
folder_aba: ABA
aba_intro: 'Aula 14: corpos articulados, forma dos slides (eixos do mundo, ponto O_i), f_i = P_i α_i +
  β_i.'
aba_link: Elo mostrado
aba_D: D_i = H_iᵀ P_i H_i de todos os elos [{unit}]
aba_P: P_{i} do elo {link} (6×6, linear primeiro) [kg | kg·m; kg·m | kg·m²]
aba_beta: β_{i} do elo {link} = [força; momento em O_i] [N; N·m]
aba_qdd: 'θ̈ [{unit}]: linha 1 pelo ABA (O(n)), linha 2 por M⁻¹(τ − Cθ̇ − Fθ̇ − G)'
aba_diff: máx |diferença| = {diff} {unit}
unavailable: 'Indisponível neste estado: {reason}'
analysis_internal_error: Erro interno (registrado no servidor).
no_state: Sem estado ainda.
folder_spatial: Operadores espaciais
spatial_intro: 'Aula 12: as recursões escritas como matrizes empilhadas (slides 57–60). Linha 1: pelos
  operadores; linha 2: valor direto do motor.'
id_M: H*Φ*MΦH = M(θ) [{unit}]
id_Cqd: H*Φ*(MΦa + b) = Cθ̇ [{unit}]
id_G: H*Φ*MΦEα₀ = G [{unit}]
id_JT: H*Φ*B = Jᵀ [m nas colunas lineares, 1 nas angulares]
id_left: pelos operadores
id_right: direto
id_diff: máx |diferença| = {diff}
spatial_big: 'Φ e M são {rows} × {rows} (6n × 6n), H é {rows} × {n}, E e B são {rows} × 6: grandes demais
  para mostrar com n = {n} > 3; só as identidades.'
spatial_phi: Φ ({rows} × {rows}, adimensional e m)
spatial_H: H ({rows} × {n}, adimensional)
spatial_Mbig: M ({rows} × {rows}, kg, kg·m, kg·m²)
folder_ops: Espaço operacional
ops_intro: 'Aula 15: M̄ẍ + C̄ẋ + F̄ẋ + Ḡ = f, f = J⁻ᵀτ (slides 66–68); tarefa {task}.'
task_full: completa [posição; orientação] (linhas lineares em m, angulares em rad)
task_planar: planar (x₁, x₂ em m; ângulo em rad)
ops_unavailable: 'Espaço operacional indisponível para este robô/estado: {reason}'
ops_Mbar: M̄ = J⁻ᵀ M J⁻¹ [kg nas linhas lineares, kg·m² nas angulares, kg·m cruzado]
ops_Cbar: C̄ẋ [N; N·m]
ops_Fbar: F̄ẋ (atrito viscoso) [N; N·m]
ops_Gbar: Ḡ = J⁻ᵀG [N; N·m]
ops_f: f = J⁻ᵀτ [N; N·m]
ops_cond: κ(J) = {cond} (adimensional; depende da unidade de comprimento)
ops_singular: '⚠ Perto de uma singularidade: κ(J) = {cond} > {limit}. M̄ cresce sem limite numa direção
  e J⁻ᵀτ amplifica erros.'
push_force: 'Empurrão: força F no efetuador [N]'
push_moment: 'Empurrão: momento T no efetuador [N·m]'
push_planar: Empurrão f = (F₁ [N], F₂ [N], T [N·m])
push_hint: 'Em coordenadas da tarefa. Braço em repouso, gravidade compensada: τ = G + Jᵀf.'
push_title: Experimento do empurrão (θ̇ = 0, τ = G + Jᵀf, f = {f})
push_rows: 'ẍ [m/s²; rad/s²]: linha 1 M̄⁻¹f (tarefa), linha 2 J θ̈ com θ̈ da dinâmica direta'
push_diff: máx |diferença| = {diff} m/s² (ou rad/s²)
push_bad: O empurrão precisa de números finitos.
unit_M_revolute: kg·m²
unit_M_mixed: kg·m² (rot.), kg·m (misto), kg (prism.)
unit_tau_revolute: N·m
unit_tau_mixed: N·m (rot.) / N (prism.)
unit_qdd_revolute: rad/s²
unit_qdd_mixed: rad/s² (rot.) / m/s² (prism.)
status_ready: 'Pronto: {title}.'
error: '**Erro** — nada foi alterado. Motivo: {reason}'
internal_error: '**Erro interno** — nada foi alterado e a sessão continua; detalhes no terminal do servidor.'
lesson_not_finite: A resposta precisa de números finitos (nan, inf ou um número grande demais, como 1e999,
  não valem).
# ---- joining a class (app/lab/views/account.py)
folder_class: Turma
class_guest: 'Você está como **convidado**: nada do que fizer aqui é guardado. Entre numa turma para guardar
  seu trabalho e voltar a ele em qualquer aparelho.'
class_no_store: 'Este servidor não guarda trabalho: tudo o que fizer aqui se perde ao fechar a aba.'
class_code: Código da turma
class_code_hint: As 6 letras e algarismos que o professor deu (sem 0, O, 1 ou I).
class_name: Seu nome
class_number: Número de estudante
class_number_hint: 'Sua matrícula (letras, algarismos, ponto, traço): única na turma.'
class_join: Entrar na turma
class_resume_code: Código de retorno
class_resume_hint: O código que o laboratório lhe deu ao entrar na turma (XXXX-XXXX-XXXX).
class_resume: Voltar ao meu trabalho
class_working: Um momento…
class_joined: '**{name}** ({number}), turma **{code}**: seu trabalho é guardado.'
class_resume_note: 'Seu código de retorno: **`{resume}`** — anote-o: com ele você volta ao seu trabalho
  em qualquer aparelho. Ninguém mais o vê.'
class_saved: ✓ Trabalho salvo.
class_not_saved: '⚠ **Não salvo** ({reason}): o laboratório continua e salva assim que puder.'
class_refused: '**Não foi possível** — {reason}'
class_restored: 'Seu trabalho voltou: {robot}, {attempts} tentativas de exercício.'
lesson_identity: 'Os números dos seus exercícios vêm da sua matrícula na turma: **{name}** ({number}).'
class_link: 'Para este navegador voltar sozinho ao seu trabalho quando a página recarregar, abra [o seu
  link pessoal]({link}) (e guarde-o nos favoritos). Num computador compartilhado, ao terminar: [sair deste
  navegador]({leave}).'
# the teacher's room (issue 14): the solution gate, lessons open / closed, the banner, watching
lesson_solution_wait: 'Um momento… (conferindo se a solução já pode aparecer)'
lesson_solution_after_wrong: 'A solução aparece depois de {need} tentativas erradas (você tem {wrong}).'
lesson_solution_after_deadline: 'A solução aparece depois do prazo desta aula ({deadline}).'
lesson_solution_no_deadline: 'sem prazo marcado ainda'
lesson_solution_never: 'A solução desta questão não foi liberada pelo seu professor.'
lesson_solution_unsaved: 'A sua última tentativa ainda está sendo salva: tente de novo em instantes.'
lesson_solution_join: 'Esse identificador é o de um estudante de uma turma: entre na turma (pasta Turma) para ver as suas soluções.'
lesson_closed: 'A aula {lesson} está fechada pelo professor: ela ainda não pode ser aberta.'
lesson_closed_mark: '(fechada)'
lesson_closed_now: '🔒 Esta aula foi fechada pelo professor: você ainda a vê, mas não a pode abrir de novo depois de sair dela.'
class_banner: '**Mensagem do professor:** {text}'
watch_note: 'Vendo o laboratório de **{name}** ({number}) — somente leitura'
watch_failed: 'Não foi possível abrir o laboratório desse estudante: {reason}'
watch_unavailable: 'conexão recusada: este servidor não tem a sala do professor'
watch_signed_out: 'conexão recusada: entre como professor para ver o laboratório de um estudante'
watch_not_yours: 'conexão recusada: esse estudante não é de uma turma sua'
intro_watch: 'o laboratório de um estudante como ele está agora: o que você muda aqui não chega a ele e não é salvo.'
