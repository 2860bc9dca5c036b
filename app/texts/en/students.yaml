# Texts of the students' JSON API (app/web/routers/students.py, app/web/auth.py): shown in both
# languages (an API answer has no language of its own). Key: text; {fields} the same as in Portuguese.

students_no_store: this server keeps no student records (it was started without a database)
students_db_down: the database did not answer; nothing was saved, try again in a few seconds
students_no_token: 'this needs a student''s token: send the header "Authorization: Bearer <token>" (from POST /api/classes/<code>/join or POST /api/resume)'
students_bad_token: the token is not valid (altered, from another server or for a student who no longer exists); resume with your resume code
students_expired_token: the token has expired; resume with your resume code (POST /api/resume)
students_bad_resume: this resume code is not valid
students_number_taken: 'this student number is already taken in this class: to continue that work, resume with its resume code (POST /api/resume)'
students_too_many: too many requests from this address; try again in a few seconds
students_too_many_writes: too many saves or attempts for this student; try again in a few seconds
students_no_lesson: 'there is no lesson {lesson}'
students_lesson_not_in_class: 'lesson {lesson} is not one of this class''s lessons ({lessons})'
students_no_exercise: 'lesson {lesson} has no exercise "{exercise}"'
