#pragma once
// The well store's schema and its migrations (docs/formats.md, "The well store"). Internal to
// src/wells.

#include "Connection.h"

namespace seisview::wells::detail {

/// The version of the store's schema: 0 when the database holds no seisview tables. Throws
/// WellStoreError when it holds other tables but not ours, or a version that is not a number.
int storedSchemaVersion(Connection& connection);

/// Creates the schema in an empty database, or migrates an older one step by step to
/// kSchemaVersion, all in one transaction; refuses a newer version. Returns the version found.
int prepareSchema(Connection& connection);

/// Creates the schema of exactly `version` in an empty database (1 .. kSchemaVersion): for the
/// migration tests, which need a store as an older seisview wrote it.
void createSchemaAt(Connection& connection, int version);

}  // namespace seisview::wells::detail
