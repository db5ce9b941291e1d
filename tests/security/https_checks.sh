#!/usr/bin/env bash
# Issue 18, security once the daemon leaves localhost, checked with real
# clients (curl, openssl s_client) against a started `ogns serve`:
#   tour        the README's API tour over HTTPS with a self-signed certificate
#               made here (openssl req), via tests/readme/readme_curl_tour.sh;
#               plain HTTP on the HTTPS port gets no answer.
#   protocols   TLS 1.2 and 1.3 handshakes succeed; TLS 1.0 and 1.1 are
#               refused by the server (its "protocol version" alert, with a
#               client willing to speak them: SECLEVEL=0).
#   plain_token a bearer token over plain HTTP to a non-loopback address of
#               this machine is refused (403 insecure_transport, JSON) on a
#               0.0.0.0 listener, while loopback still works and
#               --allow-plain-http-tokens lets it through. Needs a
#               non-loopback IPv4 address on this machine (skips, 77, without).
#   limits_logs repeated refused tokens from one client get 429 with
#               Retry-After and a JSON body; requests without a token still
#               pass; no token (valid or refused) appears in the daemon's log at
#               trace level.
#   tests/security/https_checks.sh MODE SOURCE_DIR OGNS_BINARY
set -euo pipefail
mode=$1
src=$2
ogns=$3
for tool in curl openssl; do
  command -v $tool >/dev/null || { echo "$tool missing (deploy/install-deps.sh installs it)"; exit 77; }
done
work=$(mktemp -d /tmp/ogns_https.XXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; [ -f "$work/serve.log" ] && { echo "--- daemon log:"; tail -20 "$work/serve.log"; }; exit 1; }

# A self-signed certificate for 127.0.0.1 / localhost, valid 2 days.
cert=$work/cert.pem key=$work/key.pem
openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -keyout "$key" -out "$cert" -days 2 \
  -subj /CN=localhost -addext "subjectAltName=IP:127.0.0.1,DNS:localhost" >/dev/null 2>&1
chmod 600 "$key"

# start_daemon URL_HOST ARGS...: starts `ogns serve` on a fresh database and a
# free port; sets $port and waits for /v1/health (scheme from $scheme).
start_daemon() {
  local host=$1
  shift
  local db=$work/db$RANDOM
  mkdir -p "$db"
  "$ogns" db --db "$db/ogns.db" migrate >/dev/null
  for _ in 1 2 3 4 5; do
    port=$(( 20000 + RANDOM % 20000 ))
    "$ogns" serve --db "$db/ogns.db" --port "$port" --workers 0 "$@" >"$work/serve.log" 2>&1 &
    pids+=($!)
    for _ in $(seq 100); do
      curl -sf --cacert "$cert" "$scheme://$host:$port/v1/health" >/dev/null 2>&1 && { dbdir=$db; return 0; }
      kill -0 "${pids[-1]}" 2>/dev/null || break
      sleep 0.1
    done
    grep -qi "address already in use" "$work/serve.log" || fail "the daemon did not start: $*"
  done
  fail "no free port"
}
token_for() {  # token_for ROLE: a new token in the current daemon's database
  "$ogns" token --db "$dbdir/ogns.db" create --role "$1" --name "t$RANDOM" | grep -o 'ogns_[A-Za-z0-9_-]*' | head -1
}

case "$mode" in
tour)
  scheme=https start_daemon 127.0.0.1 --tls-cert "$cert" --tls-key "$key"
  # Plain HTTP on the HTTPS port: the TLS handshake fails, nothing is served.
  if curl -s -m 5 "http://127.0.0.1:$port/v1/health" >/dev/null 2>&1; then fail "plain HTTP answered on the HTTPS port"; fi
  # An unknown certificate is refused by curl (the check is real).
  if curl -s -m 5 "https://127.0.0.1:$port/v1/health" >/dev/null 2>&1; then fail "curl accepted an unknown certificate"; fi
  kill "${pids[-1]}"; wait "${pids[-1]}" 2>/dev/null || true
  TOUR_SCHEME=https TOUR_CURL_FLAGS="--cacert $cert" TOUR_SERVE_ARGS="--tls-cert $cert --tls-key $key" \
    bash "$src/tests/readme/readme_curl_tour.sh" "$src" "$ogns"
  ;;
protocols)
  scheme=https start_daemon 127.0.0.1 --tls-cert "$cert" --tls-key "$key"
  for v in tls1_2 tls1_3; do
    out=$(echo | timeout 10 openssl s_client -connect "127.0.0.1:$port" -$v -CAfile "$cert" -verify_return_error 2>&1) ||
      fail "$v handshake failed: $(grep -m1 -i error <<<"$out")"
    grep -q "Verify return code: 0 (ok)" <<<"$out" || fail "$v: certificate not verified"
    echo "ok  $v accepted: $(grep -m1 -E 'Protocol *:|New, TLS' <<<"$out" | sed 's/^ *//')"
  done
  for v in tls1 tls1_1; do
    if out=$(echo | timeout 10 openssl s_client -connect "127.0.0.1:$port" -$v -cipher 'DEFAULT:@SECLEVEL=0' 2>&1); then
      fail "$v handshake succeeded: $(grep -m1 -E 'Protocol' <<<"$out")"
    fi
    grep -qi "alert protocol version" <<<"$out" || fail "$v refused, but not by the server's protocol-version alert: $(head -3 <<<"$out")"
    echo "ok  $v refused by the server (alert protocol version)"
  done
  ;;
plain_token)
  ip=$(ip -4 -o addr show scope global 2>/dev/null | awk '{split($4, a, "/"); print a[1]; exit}')
  [ -n "$ip" ] || ip=$(hostname -I 2>/dev/null | tr ' ' '\n' | grep -E '^[0-9.]+$' | grep -v '^127\.' | head -1 || true)
  [ -n "$ip" ] || { echo "SKIP: this machine has no non-loopback IPv4 address to test a network listener on"; exit 77; }
  scheme=http start_daemon 127.0.0.1 --listen 0.0.0.0
  tok=$(token_for viewer)
  grep -q "requests with a bearer token that arrive over the network are refused" "$work/serve.log" ||
    fail "no start-up warning about plain HTTP on 0.0.0.0"
  code=$(curl -s -o "$work/r.json" -w '%{http_code}' -H "Authorization: Bearer $tok" "http://$ip:$port/v1/satellites")
  [ "$code" = 403 ] || fail "token over plain HTTP to $ip answered $code, not 403"
  grep -q '"code":"insecure_transport"' "$work/r.json" || fail "no insecure_transport code: $(cat "$work/r.json")"
  grep -q -- '--tls-cert' "$work/r.json" || fail "the error does not say how to fix it: $(cat "$work/r.json")"
  echo "ok  token over plain HTTP to $ip: 403 $(head -c 160 "$work/r.json")..."
  curl -sf "http://$ip:$port/v1/health" >/dev/null || fail "health (no token) over the network refused"
  curl -sf -H "Authorization: Bearer $tok" "http://127.0.0.1:$port/v1/satellites" >/dev/null ||
    fail "token over loopback refused on the 0.0.0.0 listener"
  echo "ok  health without a token over the network and the token over loopback: 200"
  scheme=http start_daemon 127.0.0.1 --listen 0.0.0.0 --allow-plain-http-tokens
  tok=$(token_for viewer)
  curl -sf -H "Authorization: Bearer $tok" "http://$ip:$port/v1/satellites" >/dev/null ||
    fail "--allow-plain-http-tokens did not let the token through"
  echo "ok  with --allow-plain-http-tokens: 200"
  ;;
limits_logs)
  printf '{"auth_failure_limit": 3, "auth_failure_window_s": 30}\n' >"$work/cfg.json"
  scheme=https start_daemon 127.0.0.1 --tls-cert "$cert" --tls-key "$key" --config "$work/cfg.json" --log-level trace
  good=$(token_for admin)
  c() { curl -s --cacert "$cert" -o "$work/r.json" -D "$work/h.txt" -w '%{http_code}' "$@"; }
  [ "$(c -H "Authorization: Bearer $good" "https://127.0.0.1:$port/v1/satellites")" = 200 ] || fail "valid token refused"
  # A token created through the API (its secret is in a response body), then used.
  sec=$(curl -sf --cacert "$cert" -H "Authorization: Bearer $good" -H 'Content-Type: application/json' \
        -d '{"name":"x","role":"viewer"}' "https://127.0.0.1:$port/v1/tokens" | grep -o '"token":"ogns_[A-Za-z0-9_-]*' | cut -d'"' -f4)
  [ -n "$sec" ] || fail "POST /v1/tokens gave no secret"
  [ "$(c -H "Authorization: Bearer $sec" "https://127.0.0.1:$port/v1/targets")" = 200 ] || fail "the new token was refused"
  bad=()
  for i in 1 2 3; do
    bad+=("ogns_bad${i}x$RANDOM$RANDOM$RANDOM")
    code=$(c -H "Authorization: Bearer ${bad[-1]}" "https://127.0.0.1:$port/v1/satellites")
    [ "$code" = 401 ] || fail "refused token $i answered $code, not 401"
  done
  code=$(c -H "Authorization: Bearer ogns_bad4x$RANDOM$RANDOM" "https://127.0.0.1:$port/v1/satellites")
  [ "$code" = 429 ] || fail "4th refused token answered $code, not 429"
  grep -qi '^retry-after: [0-9]' "$work/h.txt" || fail "no Retry-After header: $(cat "$work/h.txt")"
  grep -q '"code":"too_many_requests"' "$work/r.json" || fail "no JSON too_many_requests body: $(cat "$work/r.json")"
  echo "ok  4th refused token: 429, $(grep -i '^retry-after' "$work/h.txt" | tr -d '\r'), $(head -c 120 "$work/r.json")..."
  [ "$(c -H "Authorization: Bearer $good" "https://127.0.0.1:$port/v1/satellites")" = 429 ] ||
    fail "a blocked client's valid token was not limited"
  [ "$(c "https://127.0.0.1:$port/v1/health")" = 200 ] || fail "health (no token) was limited"
  echo "ok  blocked client: its valid token 429 too, health without a token 200"
  kill "${pids[-1]}"; wait "${pids[-1]}" 2>/dev/null || true
  grep -q "refused bearer token from 127.0.0.1" "$work/serve.log" || fail "refused tokens are not logged (without the token)"
  for t in "$good" "$sec" "${bad[@]}"; do
    if grep -qF -- "$t" "$work/serve.log"; then fail "a token appears in the daemon log: ${t:0:9}..."; fi
    # and not even its random part
    if grep -qF -- "${t#ogns_}" "$work/serve.log"; then fail "a token's secret appears in the daemon log"; fi
  done
  echo "ok  $(wc -l <"$work/serve.log") log lines at trace level, none with any of the $(( ${#bad[@]} + 2 )) tokens used"
  ;;
*) echo "unknown mode $mode"; exit 2 ;;
esac
