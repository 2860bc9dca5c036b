"""The teacher's room without the web: what a class did, as tables (:mod:`.reports`). Pure
Python over the store and the lesson catalogue: neither viser nor the web framework."""
