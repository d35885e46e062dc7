#!/usr/bin/env bash
# Makes a throwaway certificate authority and certificates for mutual TLS, for tests and trials
# only (never for a fielded robot: keep a real CA's key off the robot and the OCU).
#   deploy/make-test-certs.sh DIR [CLIENT_NAME]
# Writes into DIR:
#   ca.pem ca.key                  the test CA
#   server.pem server.key          a server certificate for localhost, 127.0.0.1, ::1 and the
#                                  compose / pod service names (orchestrator, gateway, perception,
#                                  kinematics)
#   client.pem client.key          a client certificate, subject CN=CLIENT_NAME (default ocu-1),
#                                  O=designate test
#   orchestrator.pem/.key perception.pem/.key
#                                  the internal services' client certificates (CN=orchestrator,
#                                  CN=perception), for peers.tls and server.tls.allowed_clients
#   other-ca.pem other-client.pem other-client.key
#                                  a client certificate from an unrelated CA (must be refused)
set -euo pipefail
dir=${1:?usage: make-test-certs.sh DIR [CLIENT_NAME]}
client=${2:-ocu-1}
mkdir -p "$dir"
cd "$dir"
days=30

ca() {  # ca NAME SUBJECT
  openssl req -x509 -newkey rsa:2048 -nodes -keyout "$1.key" -out "$1.pem" -days $days -subj "$2" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign" 2> /dev/null
}
leaf() {  # leaf NAME SUBJECT CA EXTENSIONS
  openssl req -newkey rsa:2048 -nodes -keyout "$1.key" -out "$1.csr" -subj "$2" 2> /dev/null
  printf '%s\n' "$4" > "$1.ext"
  openssl x509 -req -in "$1.csr" -CA "$3.pem" -CAkey "$3.key" -CAcreateserial -out "$1.pem" -days $days \
    -extfile "$1.ext" 2> /dev/null
  rm -f "$1.csr" "$1.ext"
}

ca ca "/O=designate test/CN=designate test CA"
leaf server "/O=designate test/CN=designate server" ca \
  "subjectAltName=DNS:localhost,IP:127.0.0.1,IP:::1,DNS:orchestrator,DNS:gateway,DNS:perception,DNS:kinematics
extendedKeyUsage=serverAuth,clientAuth"
leaf client "/O=designate test/CN=$client" ca "extendedKeyUsage=clientAuth"
for service in orchestrator perception; do
  leaf $service "/O=designate test/CN=$service" ca "extendedKeyUsage=clientAuth"
done
ca other-ca "/O=somebody else/CN=another CA"
leaf other-client "/O=somebody else/CN=intruder" other-ca "extendedKeyUsage=clientAuth"
rm -f ./*.srl
chmod 600 ./*.key
echo "test certificates in $dir: ca.pem, server.pem/.key, client.pem/.key (CN=$client), orchestrator.pem/.key, perception.pem/.key, other-client.pem/.key"
