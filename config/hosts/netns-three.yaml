# Three hosts as network namespaces (deploy/netns.sh up 3): the simulator with guidance, the flight
# computer with controller and allocator, and the actuator bank on its own host, next to the
# actuators. Discovery by static unicast peers (every host's address).
# Run with: deploy/launch.sh --scenario FILE --hosts config/hosts/netns-three.yaml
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
recorder: sim
