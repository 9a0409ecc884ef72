# docker-compose file for the team of config/five_agent.yaml (5 agents), written by
#   continuum-launch config/five_agent.yaml --emit-compose FILE
# Regenerate it rather than editing it (docs/deploy.md). Build the image first,
# from the repository root:
#   docker build -f docker/Dockerfile -t continuum .
# then fly; the exit status is the monitor's verdict (0 held, 1 violated):
#   docker-compose -f FILE up --exit-code-from monitor
#   docker-compose -f FILE down
# Every service has its own network namespace on the bridge network `team`;
# DDS runs over UDPv4 only (dds_multihost.xml: no shared memory between containers).
version: "2.4"
services:
  sim:
    image: ${CONTINUUM_IMAGE:-continuum:latest}
    command: ["continuum-sim", "--truth-readers", "1", "--json", "--config", "/opt/continuum/config/five_agent.yaml", "--domain", "0", "--dds-profile", "/opt/continuum/config/dds_multihost.xml"]
    networks: [team]
  agent1:
    image: ${CONTINUUM_IMAGE:-continuum:latest}
    command: ["continuum-agent", "--id", "1", "--matched-file", "/tmp/matched.json", "--config", "/opt/continuum/config/five_agent.yaml", "--domain", "0", "--dds-profile", "/opt/continuum/config/dds_multihost.xml"]
    networks: [team]
    healthcheck:
      test: ["CMD", "test", "-f", "/tmp/matched.json"]
      interval: 2s
      timeout: 2s
      retries: 30
  agent2:
    image: ${CONTINUUM_IMAGE:-continuum:latest}
    command: ["continuum-agent", "--id", "2", "--matched-file", "/tmp/matched.json", "--config", "/opt/continuum/config/five_agent.yaml", "--domain", "0", "--dds-profile", "/opt/continuum/config/dds_multihost.xml"]
    networks: [team]
    healthcheck:
      test: ["CMD", "test", "-f", "/tmp/matched.json"]
      interval: 2s
      timeout: 2s
      retries: 30
  agent3:
    image: ${CONTINUUM_IMAGE:-continuum:latest}
    command: ["continuum-agent", "--id", "3", "--matched-file", "/tmp/matched.json", "--config", "/opt/continuum/config/five_agent.yaml", "--domain", "0", "--dds-profile", "/opt/continuum/config/dds_multihost.xml"]
    networks: [team]
    healthcheck:
      test: ["CMD", "test", "-f", "/tmp/matched.json"]
      interval: 2s
      timeout: 2s
      retries: 30
  agent4:
    image: ${CONTINUUM_IMAGE:-continuum:latest}
    command: ["continuum-agent", "--id", "4", "--matched-file", "/tmp/matched.json", "--config", "/opt/continuum/config/five_agent.yaml", "--domain", "0", "--dds-profile", "/opt/continuum/config/dds_multihost.xml"]
    networks: [team]
    healthcheck:
      test: ["CMD", "test", "-f", "/tmp/matched.json"]
      interval: 2s
      timeout: 2s
      retries: 30
  agent5:
    image: ${CONTINUUM_IMAGE:-continuum:latest}
    command: ["continuum-agent", "--id", "5", "--matched-file", "/tmp/matched.json", "--config", "/opt/continuum/config/five_agent.yaml", "--domain", "0", "--dds-profile", "/opt/continuum/config/dds_multihost.xml"]
    networks: [team]
    healthcheck:
      test: ["CMD", "test", "-f", "/tmp/matched.json"]
      interval: 2s
      timeout: 2s
      retries: 30
  mission:
    image: ${CONTINUUM_IMAGE:-continuum:latest}
    command: ["continuum-launch", "/opt/continuum/config/five_agent.yaml", "--mission-only", "--domain", "0", "--dds-profile", "/opt/continuum/config/dds_multihost.xml"]
    networks: [team]
    depends_on:
      sim:
        condition: service_started
      agent1:
        condition: service_healthy
      agent2:
        condition: service_healthy
      agent3:
        condition: service_healthy
      agent4:
        condition: service_healthy
      agent5:
        condition: service_healthy
  monitor:
    image: ${CONTINUUM_IMAGE:-continuum:latest}
    command: ["continuum-monitor", "--no-live", "--ready-file", "/tmp/monitor.ready", "--json-file", "/tmp/summary.json", "--config", "/opt/continuum/config/five_agent.yaml", "--domain", "0", "--dds-profile", "/opt/continuum/config/dds_multihost.xml"]
    networks: [team]
    healthcheck:
      test: ["CMD", "test", "-f", "/tmp/monitor.ready"]
      interval: 2s
      timeout: 2s
      retries: 30
    depends_on:
      sim:
        condition: service_started
      agent1:
        condition: service_healthy
      agent2:
        condition: service_healthy
      agent3:
        condition: service_healthy
      agent4:
        condition: service_healthy
      agent5:
        condition: service_healthy
      mission:
        condition: service_started
networks:
  team:
    driver: bridge
