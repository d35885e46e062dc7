# designate-perception for users with a registry: builds from this checkout on debian:bookworm, then
# copies the executable and the shared libraries it loads into an image FROM scratch, laid out by
# deploy/collect-rootfs.sh exactly as deploy/build-images.sh does without a registry.
#   podman build -f deploy/containers/perception.Containerfile -t designate-perception .   (from the checkout)
FROM docker.io/library/debian:bookworm AS build
COPY . /src
RUN /src/deploy/install-deps.sh \
 && cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DDESIGNATE_BUILD_TESTS=OFF \
 && cmake --build /build -j"$(nproc)" --target designate-perception designate-health \
 && /src/deploy/collect-rootfs.sh /rootfs /build/bin/designate-perception /build/bin/designate-health

FROM scratch
COPY --from=build /rootfs/ /
# The state directory the service user's (COPY makes every file root's), so that a named volume
# mounted there starts writable by it.
COPY --from=build --chown=10001:10001 /rootfs/var/lib/ /var/lib/
USER 10001:10001
# Peers' names through the C library (/etc/hosts, then DNS: etc/nsswitch.conf), as every other
# program resolves them: gRPC's own resolver asks DNS only, so a name given in /etc/hosts (a pod's
# --add-host, Kubernetes' hostAliases) would not resolve.
ENV GRPC_DNS_RESOLVER=native
WORKDIR /var/lib/designate
EXPOSE 50052
HEALTHCHECK --interval=10s --timeout=3s --start-period=10s --retries=3 \
  CMD ["/usr/local/bin/designate-health", "--server", "127.0.0.1:50052"]
ENTRYPOINT ["/usr/local/bin/designate-perception"]
CMD ["--listen", "0.0.0.0:50052"]
