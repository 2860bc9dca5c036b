# Textos da parte web (app/web) e dos cálculos longos (app/jobs.py).
# Chave: texto; {campos} iguais aos do inglês (tests/test_texts.py confere).

# --- Página inicial (app/web/routers/pages.py)
start_html_lang: pt-BR
start_tagline: Laboratório interativo de dinâmica de manipuladores robóticos
start_intro: Cada estudante move o seu braço, edita massas e inércias e vê M(θ), C(θ, θ̇), G(θ), as energias
  e a passividade mudarem ao vivo. Funciona sem internet.
start_lab: Abrir o laboratório
start_docs: API JSON (documentação OpenAPI)
start_teacher: Sala do professor
start_robots: Robôs da biblioteca
start_joint: junta
start_joints: juntas
start_parameters: parâmetros e relatório (JSON)
start_other_language: English
start_none: Nenhum robô disponível.
start_view_planar: planar
start_view_spatial: espacial
start_kind_arm: braço
start_kind_free_body: corpo livre

# --- Recusas da API e do relay do laboratório (errors.py, security.py, app/server.py): mostradas nas duas línguas
web_body_too_large: 'corpo da requisição grande demais: este endpoint aceita no máximo {size}'
web_invalid_length: cabeçalho Content-Length inválido
web_origin_missing: 'conexão recusada: falta o cabeçalho Origin'
web_origin_foreign: 'conexão recusada: a origem {origin} não é a deste servidor'
web_origin_several: 'conexão recusada: mais de um Origin'
web_too_many_new: conexões novas demais deste endereço; tente de novo em alguns segundos
web_too_many_tabs: abas abertas demais deste endereço (no máximo {limit})
web_port_in_use: não é possível escutar em {address} ({reason}); a porta está em uso? tente --port

# --- Cálculos longos (app/jobs.py: BusyError, JobTimeoutError)
jobs_busy_owner: Você já tem um cálculo longo em andamento; espere ele terminar.
jobs_busy_queue: O servidor está ocupado com outros cálculos longos; tente de novo em alguns segundos.
jobs_timeout: O cálculo passou de {seconds} s e foi interrompido; peça menos de uma vez.
jobs_failed: O cálculo foi interrompido (o processo de trabalho parou); tente de novo.

# --- POST /api/inertia: o que cada tensor é (app/web/routers/inertia.py)
inertia_about_I_shape: em relação ao centro de massa C, nos eixos da própria forma (arestas da caixa,
  eixo do cilindro e da barra ao longo de z)
inertia_about_I_c: 'em relação ao centro de massa C, nos eixos do referencial do elo: I_c = R I_forma
  Rᵀ'
inertia_about_I_origin: em relação à origem O do referencial do elo, nos seus eixos, pelo teorema dos
  eixos paralelos I^O = I_c + m(‖r‖²𝓘 − r rᵀ), r = com de O a C (slide 9)
inertia_about_principal: momentos principais (em ordem crescente) e eixos (colunas, nos eixos do referencial)
  de I_c (about_com) e de I^O (about_origin)
