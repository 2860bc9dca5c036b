# Textos da sala do professor (app/web/teacher/: páginas, recusas da API JSON; o comando
# `teacher`; a trava das soluções dos estudantes). Chave: texto; {campos} iguais aos do inglês.

teacher_app: Dinâmica Lab — sala do professor
teacher_sign_in: Entrar
teacher_sign_out: Sair
teacher_email: E-mail
teacher_password: Senha
teacher_no_account: "Ainda sem conta? Quem administra o servidor cria uma: python -m app teacher add EMAIL"
teacher_bad_sign_in: Esse e-mail e essa senha não correspondem a uma conta.
teacher_slow_down: Muitas tentativas de entrar sem sucesso. Espere {seconds} s e tente de novo.
teacher_signed_in_as: "Conectado como {name} ({email})."
teacher_classes: Suas turmas
teacher_no_classes: Você ainda não tem turma.
teacher_new_class: Nova turma
teacher_code: Código
teacher_class_name: Nome da turma
teacher_language: Idioma
teacher_lessons: Aulas
teacher_lessons_in_order: "Aulas, na ordem em que a turma as faz (ex.: 5, 1, 7; vazio: todas)"
teacher_course_lessons: As aulas do curso
teacher_deadlines_later: Prazos, abrir e fechar aulas e a política de cada exercício ficam na página da turma.
teacher_solution_policy: Política de soluções
teacher_policy_never: nunca
teacher_policy_deadline: depois do prazo da aula
teacher_policy_after_wrong: depois de N tentativas erradas
teacher_policy_always: sempre
teacher_policy_class: "a da turma ({policy})"
teacher_wrong_needed: Tentativas erradas necessárias (N)
teacher_create: Criar a turma
teacher_students: Estudantes
teacher_student: Estudante
teacher_number: Matrícula
teacher_last_seen: Visto por último
teacher_lesson: Aula
teacher_lesson_n: "Aula {lesson}"
teacher_total: Total
teacher_cell: "passos {done}/{steps} · certos {right}/{attempted}"
teacher_cell_total: "certos {right}/{attempted}"
teacher_cell_legend: "passos feitos / passos da aula · exercícios certos / exercícios tentados"
teacher_no_students: Nenhum estudante entrou ainda.
teacher_roster: Turma
teacher_live_roster: Turma ao vivo (projetor)
teacher_roster_refreshes: Esta página se recarrega a cada {seconds} s.
teacher_back_to_class: Voltar à turma
teacher_back: Voltar
teacher_sheet: Folha de entrada (imprimir)
teacher_sheet_open: "Num computador ou celular na rede da sala, abra"
teacher_sheet_code: "Abra o laboratório e digite o código da turma {code}."
teacher_sheet_name: Digite o seu nome e a sua matrícula.
teacher_sheet_keep: "Anote o código de retomada que aparecer: ele traz o seu trabalho de volta em qualquer aparelho."
teacher_gradebook_csv: Notas (CSV)
teacher_gradebook_json: Notas (JSON)
teacher_no_lab_here: Este servidor não tem um laboratório ao vivo no seu processo; enviar um passo ou mostrar um aviso não chega às abas dos estudantes.
teacher_push_title: Mostrar a todos
teacher_lesson_start: o início da aula
teacher_push: Enviar à turma
teacher_pushed: O passo foi enviado a {tabs} abas abertas da turma.
teacher_banner: Aviso
teacher_banner_send: Mostrar o aviso
teacher_banner_shown: O aviso foi guardado e mostrado em {tabs} abas abertas da turma.
teacher_done: Feito
teacher_exercises: Exercícios
teacher_exercise: Exercício
teacher_attempts: Tentativas
teacher_share_right: Parcela certa
teacher_common_wrong: Respostas erradas mais comuns
teacher_no_exercises: As aulas da turma não têm exercícios.
teacher_save: Salvar
teacher_lesson_control: Aulas
teacher_open_closed: Aberta ou fechada
teacher_open: aberta
teacher_closed: fechada
teacher_deadline: Prazo
teacher_teachers: Professores
teacher_role_owner: responsável
teacher_role_co: coprofessor
teacher_add_co_teacher: Adicionar um coprofessor
teacher_watch_lab: Abrir o laboratório do estudante (só leitura)
teacher_reset_resume: Novo código de retomada
teacher_new_resume_title: "Um novo código de retomada para {name}"
teacher_new_resume_once: "Entregue-o ao estudante agora: ele aparece só esta vez, e o código antigo deixou de valer."
teacher_when: Quando
teacher_answer: Resposta
teacher_verdict: Veredito
teacher_verdict_right: certa
teacher_verdict_wrong: errada
teacher_verdict_unreadable: ilegível
teacher_verdict_not_finite: não é um número finito
teacher_no_attempts: Nenhuma tentativa ainda.
teacher_tokens: Tokens da API
teacher_tokens_hint: "Um token deixa os seus scripts lerem as suas turmas pela API JSON (/docs, tag teacher): envie-o como Authorization: Bearer <token>."
teacher_token_name: Para que serve
teacher_token_create: Criar um token
teacher_token_once: "Copie o token agora: ele aparece só esta vez."
teacher_token_revoke: Revogar
teacher_created: Criado
teacher_revoked: Revogado
teacher_no_tokens: Nenhum token ainda.
teacher_refused: Não foi possível
teacher_no_store: este servidor não guarda registros (foi iniciado sem banco de dados)
teacher_db_down: o banco de dados não respondeu; nada foi mudado, tente de novo em alguns segundos
teacher_no_session: entre primeiro (sem sessão de professor, ou ela terminou)
teacher_bad_api_token: não é um token de API de professor válido (ou foi revogado)
teacher_student_token: um token de estudante não abre a sala do professor
teacher_csrf: "o código de segurança do formulário falta ou está errado: recarregue a página e tente de novo"
teacher_no_class: "você não tem turma com o código {class_code}"
teacher_no_lesson: "a turma não tem a aula {lesson}"
teacher_no_exercise: "a aula {lesson} não tem o exercício {exercise}"
teacher_no_step: "a aula {lesson} não tem o passo {step}"
teacher_no_student: "a turma não tem o estudante {id}"
teacher_no_token: "você não tem um token de API {id} em vigor"
teacher_no_lab: este servidor não roda um laboratório ao vivo no seu processo; nada pode ser enviado às abas dos estudantes
teacher_banner_kept_no_lab: o aviso foi guardado, mas este servidor não roda um laboratório ao vivo no seu processo para mostrá-lo nas abas dos estudantes
teacher_unknown_lessons: "o curso não tem a aula {lessons} (as suas aulas: {known})"
teacher_bad_lessons_text: "as aulas são números inteiros separados por vírgulas (5, 1, 7), não {text}"
teacher_bad_policy_kind: "uma política de soluções é uma de {choices}"
teacher_deadline_not_in_class: "a aula {lesson} não é da turma, então não tem prazo"
teacher_bad_deadline_text: um prazo é uma data e uma hora (ou fica vazio)
teacher_solution_locked_never: "a solução deste exercício não é mostrada na sua turma"
teacher_solution_locked_deadline: "a solução deste exercício aparece depois do prazo da aula"
teacher_solution_locked_after_wrong: "a solução deste exercício aparece depois de {wrong} tentativas erradas ({done} até agora)"
teacher_cli_added: "conta de professor {email} ({name}) criada"
teacher_cli_password_set: "nova senha definida para {email}"
teacher_cli_none: "nenhuma conta de professor: python -m app teacher add EMAIL"
teacher_cli_ask: "Senha de {email}: "
teacher_cli_again: "A mesma senha de novo: "
teacher_cli_mismatch: as duas senhas são diferentes
teacher_cli_no_password: nenhuma senha veio pela entrada padrão
