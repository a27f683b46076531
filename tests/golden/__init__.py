"""Golden regression suite: every recipe of every problem against a stored, reviewed summary."""
