# Texts of the teacher's room (app/web/teacher/: pages, JSON API refusals; the `teacher` CLI;
# the students' solution gate). Key: text; {fields} the same as in Portuguese.

teacher_app: Dinâmica Lab — teacher's room
teacher_sign_in: Sign in
teacher_sign_out: Sign out
teacher_email: E-mail
teacher_password: Password
teacher_no_account: "No account yet? Whoever runs the server creates one: python -m app teacher add EMAIL"
teacher_bad_sign_in: That e-mail and password do not match an account.
teacher_slow_down: Too many failed sign-ins. Wait {seconds} s and try again.
teacher_signed_in_as: "Signed in as {name} ({email})."
teacher_classes: Your classes
teacher_no_classes: You have no class yet.
teacher_new_class: New class
teacher_code: Code
teacher_class_name: Class name
teacher_language: Language
teacher_lessons: Lessons
teacher_lessons_in_order: "Lessons, in the order the class takes them (e.g. 5, 1, 7; empty: all)"
teacher_course_lessons: The course's lessons
teacher_deadlines_later: Deadlines, opening and closing lessons and each exercise's policy are set on the class's page.
teacher_solution_policy: Solution policy
teacher_policy_never: never
teacher_policy_deadline: after the lesson's deadline
teacher_policy_after_wrong: after N wrong attempts
teacher_policy_always: always
teacher_policy_class: "the class's ({policy})"
teacher_wrong_needed: Wrong attempts needed (N)
teacher_create: Create the class
teacher_students: Students
teacher_student: Student
teacher_number: Number
teacher_last_seen: Last seen
teacher_lesson: Lesson
teacher_lesson_n: "Lesson {lesson}"
teacher_total: Total
teacher_cell: "steps {done}/{steps} · right {right}/{attempted}"
teacher_cell_total: "right {right}/{attempted}"
teacher_cell_legend: "steps done / steps of the lesson · exercises right / exercises attempted"
teacher_no_students: No student has joined yet.
teacher_roster: Roster
teacher_live_roster: Live roster (projector)
teacher_roster_refreshes: This page reloads itself every {seconds} s.
teacher_back_to_class: Back to the class
teacher_back: Back
teacher_sheet: Join sheet (print)
teacher_sheet_open: "On a computer or phone on the classroom network, open"
teacher_sheet_code: "Open the lab and type the class code {code}."
teacher_sheet_name: Type your name and your student number.
teacher_sheet_keep: "Write down the resume code you are shown: it brings your work back on any device."
teacher_gradebook_csv: Gradebook (CSV)
teacher_gradebook_json: Gradebook (JSON)
teacher_no_lab_here: This server has no live lab in its process, so pushing a step and showing a banner cannot reach the students' tabs.
teacher_push_title: Show everyone
teacher_lesson_start: the lesson's start
teacher_push: Push to the class
teacher_pushed: The step was sent to {tabs} open tabs of the class.
teacher_banner: Message banner
teacher_banner_send: Show the message
teacher_banner_shown: The message is kept and was shown in {tabs} open tabs of the class.
teacher_done: Done
teacher_exercises: Exercises
teacher_exercise: Exercise
teacher_attempts: Attempts
teacher_share_right: Share right
teacher_common_wrong: Most common wrong answers
teacher_no_exercises: The class's lessons have no exercises.
teacher_save: Save
teacher_lesson_control: Lessons
teacher_open_closed: Open or closed
teacher_open: open
teacher_closed: closed
teacher_deadline: Deadline
teacher_teachers: Teachers
teacher_role_owner: owner
teacher_role_co: co-teacher
teacher_add_co_teacher: Add a co-teacher
teacher_watch_lab: Open their lab (read-only)
teacher_reset_resume: New resume code
teacher_new_resume_title: "A new resume code for {name}"
teacher_new_resume_once: "Give it to the student now: it is shown only this once, and their old code no longer works."
teacher_when: When
teacher_answer: Answer
teacher_verdict: Verdict
teacher_verdict_right: right
teacher_verdict_wrong: wrong
teacher_verdict_unreadable: unreadable
teacher_verdict_not_finite: not a finite number
teacher_no_attempts: No attempt yet.
teacher_tokens: API tokens
teacher_tokens_hint: "A token lets your scripts read your classes through the JSON API (/docs, tag teacher): send it as Authorization: Bearer <token>."
teacher_token_name: What it is for
teacher_token_create: Create a token
teacher_token_once: "Copy the token now: it is shown only this once."
teacher_token_revoke: Revoke
teacher_created: Created
teacher_revoked: Revoked
teacher_no_tokens: No token yet.
teacher_refused: That did not work
teacher_no_store: this server keeps no records (it was started without a database)
teacher_db_down: the database did not answer; nothing was changed, try again in a few seconds
teacher_no_session: sign in first (no teacher's session, or it ended)
teacher_bad_api_token: not a valid teacher's API token (or it was revoked)
teacher_student_token: a student's token does not open the teacher's room
teacher_csrf: "the form's security token is missing or wrong: reload the page and try again"
teacher_no_class: "you have no class with the code {class_code}"
teacher_no_lesson: "the class has no lesson {lesson}"
teacher_no_exercise: "lesson {lesson} has no exercise {exercise}"
teacher_no_step: "lesson {lesson} has no step {step}"
teacher_no_student: "the class has no student {id}"
teacher_no_token: "you have no live API token {id}"
teacher_no_lab: this server runs no live lab in its process, so nothing can be pushed to the students' tabs
teacher_banner_kept_no_lab: the message is kept, but this server runs no live lab in its process to show it in the students' tabs
teacher_unknown_lessons: "the course has no lesson {lessons} (its lessons: {known})"
teacher_bad_lessons_text: "lessons are whole numbers separated by commas (5, 1, 7), not {text}"
teacher_bad_policy_kind: "a solution policy is one of {choices}"
teacher_deadline_not_in_class: "lesson {lesson} is not one of the class's, so it has no deadline"
teacher_bad_deadline_text: a deadline is a date and a time (or left empty)
teacher_solution_locked_never: "this exercise's solution is not shown in your class"
teacher_solution_locked_deadline: "this exercise's solution is shown after the lesson's deadline"
teacher_solution_locked_after_wrong: "this exercise's solution is shown after {wrong} wrong attempts ({done} so far)"
teacher_cli_added: "teacher account {email} ({name}) created"
teacher_cli_password_set: "new password set for {email}"
teacher_cli_none: "no teacher accounts: python -m app teacher add EMAIL"
teacher_cli_ask: "Password for {email}: "
teacher_cli_again: "The same password again: "
teacher_cli_mismatch: the two passwords differ
teacher_cli_no_password: no password was given on standard input
