# The wells tests: the store over SQLite and PostgreSQL (being written).
