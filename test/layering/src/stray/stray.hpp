// Fixture: a folder no library declares.
