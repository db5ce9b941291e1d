// `ogns token create|list|revoke`: API token administration on the database
// directly (bootstrap: the first admin token must come from here).

#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "server/command_registry.h"
#include "storage/audit_log.h"
#include "storage/database.h"
#include "storage/token_store.h"

namespace ogns::server {
namespace {

struct TokenFlags {
  std::string db = "var/ogns.db";
  std::string role = "viewer";
  std::string name;
  std::int64_t id = 0;
  bool json = false;
};

void setupToken(CLI::App& app) {
  auto f = std::make_shared<TokenFlags>();
  CLI::App* cmd = app.add_subcommand("token", "Create, list and revoke API tokens (stored hashed).\n"
                                              "Example: ogns token create --role operator --name ops-console");
  cmd->require_subcommand(1);
  cmd->add_option("--db", f->db, "SQLite database file or postgresql:// URL; env OGNS_DB")->envname("OGNS_DB")->capture_default_str();

  CLI::App* create = cmd->add_subcommand("create", "Create a token; its secret is printed once");
  create->add_option("--role", f->role, "viewer (read) | operator (plan, approve, upload) | admin (tokens, config)")
      ->check(CLI::IsMember({"viewer", "operator", "admin"}))
      ->capture_default_str();
  create->add_option("--name", f->name, "A label for the token (who or what uses it)")->required();
  create->add_flag("--json", f->json, "Print the token as JSON");
  create->callback([f] {
    storage::Database db = storage::Database::open(f->db);
    auto t = db.transaction([&] {
      auto created = storage::TokenStore(db).create(f->name, *storage::parseRole(f->role));
      storage::AuditEntry a;
      a.actor = "cli";
      a.action = "token create";
      a.object = "token:" + std::to_string(created.record.id);
      a.status = 201;
      a.details = nlohmann::json{{"role", f->role}, {"name", f->name}}.dump();
      storage::AuditLog(db).append(a);
      return created;
    });
    if (f->json) {
      std::cout << nlohmann::json{{"id", t.record.id}, {"name", t.record.name}, {"role", f->role}, {"token", t.secret}}.dump()
                << "\n";
    } else {
      std::cout << t.secret << "\n";
      std::cerr << "token " << t.record.id << " (" << f->role << ", '" << f->name
                << "') created; the secret above is shown only now.\n"
                << "use it as: curl -H 'Authorization: Bearer " << t.secret.substr(0, 10) << "...' ...\n";
    }
  });

  CLI::App* list = cmd->add_subcommand("list", "List tokens (secrets are never shown)");
  list->add_flag("--json", f->json, "JSON output");
  list->callback([f] {
    storage::Database db = storage::Database::open(f->db);
    const auto tokens = storage::TokenStore(db).list();
    if (f->json) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& t : tokens)
        out.push_back({{"id", t.id}, {"name", t.name}, {"role", storage::roleName(t.role)}, {"prefix", t.prefix},
                       {"created_at", t.created_at}, {"revoked_at", t.revoked_at ? nlohmann::json(*t.revoked_at) : nlohmann::json()}});
      std::cout << out.dump(2) << "\n";
      return;
    }
    std::cout << "id  role      prefix      created                   revoked  name\n";
    for (const auto& t : tokens) {
      std::printf("%-3lld %-9s %-11s %-25s %-8s %s\n", static_cast<long long>(t.id), storage::roleName(t.role),
                  t.prefix.c_str(), t.created_at.c_str(), t.revoked_at ? "yes" : "no", t.name.c_str());
    }
  });

  CLI::App* revoke = cmd->add_subcommand("revoke", "Revoke a token by id");
  revoke->add_option("id", f->id, "Token id (from 'ogns token list')")->required();
  revoke->callback([f] {
    storage::Database db = storage::Database::open(f->db);
    db.transaction([&] {
      storage::TokenStore(db).revoke(f->id);
      storage::AuditEntry a;
      a.actor = "cli";
      a.action = "token revoke";
      a.object = "token:" + std::to_string(f->id);
      a.status = 204;
      storage::AuditLog(db).append(a);
    });
    std::cerr << "token " << f->id << " revoked\n";
  });
}

const CommandRegistrar kRegistrar{"token", 80, &setupToken};

}  // namespace
}  // namespace ogns::server
