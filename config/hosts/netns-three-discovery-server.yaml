# netns-three.yaml's hosts, discovering through a Fast DDS discovery server on the simulator host
# (server id 0; the launcher starts it: deploy/discovery-server.sh 10.210.0.1 11811 0).
hosts:
  - name: sim
    address: 10.210.0.1
    prefix: ip netns exec fcs1
    services: [plant, guidance]
  - name: flight-computer
    address: 10.210.0.2
    prefix: ip netns exec fcs2
    services: [controller, allocator, fdir]   # fdir runs only when the scenario names an fdir preset
  - name: actuators
    address: 10.210.0.3
    prefix: ip netns exec fcs3
    services: [actuator_bank]
discovery_server:
  host: sim
  port: 11811
recorder: sim
