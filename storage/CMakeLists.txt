# ogns_storage: the system of record, SQLite (default) or PostgreSQL (libpq,
# issue 18). May use ogns_core, SQLite, libpq and
# OpenSSL's libcrypto (SHA-256 of archived files and API tokens); no HTTP, no
# parsing of external formats (that is ingest/, orchestrated from api/).
ogns_add_layer(ogns_storage)
target_link_libraries(ogns_storage PUBLIC ogns_core SQLite::SQLite3 PkgConfig::LIBPQ OpenSSL::Crypto)
