# Textos da API JSON dos estudantes (app/web/routers/students.py, app/web/auth.py): mostrados nas
# duas línguas (uma resposta da API não tem língua própria). Chave: texto; {campos} iguais aos do inglês.

students_no_store: este servidor não guarda registros de estudantes (foi iniciado sem banco de dados)
students_db_down: o banco de dados não respondeu; nada foi salvo, tente de novo em alguns segundos
students_no_token: 'é preciso o token de um estudante: envie o cabeçalho "Authorization: Bearer <token>" (de POST /api/classes/<code>/join ou POST /api/resume)'
students_bad_token: o token não é válido (alterado, de outro servidor ou de um estudante que não existe mais); retome com o seu código de retomada
students_expired_token: o token expirou; retome com o seu código de retomada (POST /api/resume)
students_bad_resume: este código de retomada não é válido
students_number_taken: 'este número de estudante já está em uso nesta turma: para continuar aquele trabalho, retome com o código de retomada dele (POST /api/resume)'
students_too_many: pedidos demais deste endereço; tente de novo em alguns segundos
students_too_many_writes: salvamentos ou tentativas demais deste estudante; tente de novo em alguns segundos
students_no_lesson: 'não há aula {lesson}'
students_lesson_not_in_class: 'a aula {lesson} não é uma das aulas desta turma ({lessons})'
students_no_exercise: 'a aula {lesson} não tem exercício "{exercise}"'
