# ogns from Debian packages only: build stage with the -dev packages, run
# stage with the runtime libraries. docker build -f deploy/Dockerfile .
FROM debian:12 AS build
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake pkg-config git ca-certificates \
      libeigen3-dev liberfa-dev libgeographiclib-dev zlib1g-dev libsqlite3-dev libssl-dev libexpat1-dev \
      libboost-dev nlohmann-json3-dev libspdlog-dev libfmt-dev libcli11-dev npm \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# The dashboard's vendored libraries, pinned by web/package-lock.json (the test-only playwright-core left out).
RUN cd web && npm ci --omit=dev --no-audit --no-fund
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DOGNS_BUILD_TESTS=OFF -DOGNS_BUILD_BENCH=OFF \
    && cmake --build /build -j"$(nproc)" --target ogns

FROM debian:12
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libgeographiclib23 libsqlite3-0 libssl3 libexpat1 zlib1g libspdlog1.10 libfmt9 ca-certificates \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --home /var/lib/ogns --create-home ogns
COPY --from=build /build/server/ogns /usr/local/bin/ogns
COPY --from=build /build/server/web /usr/local/share/ogns/web
COPY deploy/ogns.example.jsonc /etc/ogns/ogns.jsonc
USER ogns
WORKDIR /var/lib/ogns
ENV OGNS_DB=/var/lib/ogns/ogns.db OGNS_LISTEN=0.0.0.0 OGNS_REPROCESS=off
EXPOSE 8080
ENTRYPOINT ["/usr/local/bin/ogns"]
CMD ["serve", "--config", "/etc/ogns/ogns.jsonc", "--listen", "0.0.0.0"]
