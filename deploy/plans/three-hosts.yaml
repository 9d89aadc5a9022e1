# ZZU on three hosts of a 10.77.0.0/24 swarm network: the coordinator and the group agents on
# one, the robots on the other two. On each host: swarmform launch three-hosts.yaml --host NAME
scenario: ../../scenarios/zzu.yaml
dds: cyclonedds
domain: 7
hosts:
  - {name: base, address: 10.77.0.1, coordinator: true, groups: 0-2}
  - {name: rack1, address: 10.77.0.2, robots: 0-15, robots_per_agent: 8}
  - {name: rack2, address: 10.77.0.3, robots: 16-31, robots_per_agent: 8}
