#pragma once
// A PostgreSQL server of the test process's own: a fresh cluster in a new folder under /tmp on
// first use (initdb, or a copy of the pristine cluster an earlier process kept in
// /tmp/seisview-pgtemplate-*), reached only through a Unix socket there, stopped and removed at
// exit. A watchdog process stops it when the test process dies without exiting (a crash, a kill),
// and a later start removes what a run left behind.

#include <string>

namespace seisview::test {

/// Starts the server on first use. False, with the reason in `why`, when it cannot start: no
/// PostgreSQL installed (the reason names the package) or the start failed (its log). Tests
/// that need the server fail on false; they do not skip.
bool postgresAvailable(std::string* why = nullptr);

/// Creates a new, empty database on the server and returns its URI,
/// postgresql://seisview@/NAME?host=SOCKETDIR&port=PORT. Throws std::runtime_error when the
/// server cannot start.
std::string freshDatabaseUri();

}  // namespace seisview::test
