#!/bin/bash
# capture.sh start <tag> | stop <tag>
# Captures on every non-lo interface (each separately) and on "any" (to attribute by ifname).
set -u
DIR=/tmp/ddsproto/captures; mkdir -p $DIR
tag=$2
ifaces=$(ls /sys/class/net | grep -v '^lo$')
if [ "$1" = start ]; then
  for i in $ifaces; do
    tcpdump -i $i -n -U -w $DIR/$tag.$i.pcap >$DIR/$tag.$i.log 2>&1 & echo $! > $DIR/$tag.$i.pid
  done
  tcpdump -i any -n -U -w $DIR/$tag.any.pcap >$DIR/$tag.any.log 2>&1 & echo $! > $DIR/$tag.any.pid
  sleep 1.5
else
  sleep 1
  for f in $DIR/$tag.*.pid; do kill -INT $(cat $f) 2>/dev/null; done
  sleep 1
  for i in $ifaces; do
    n=$(tcpdump -r $DIR/$tag.$i.pcap -n 2>/dev/null | wc -l)
    echo "CAPTURE $tag iface=$i packets=$n ($(grep -o 'tcpdump: [^ ].*' $DIR/$tag.$i.log | head -1))"
    rtps=$(tcpdump -r $DIR/$tag.$i.pcap -n 'udp and udp[8:4] = 0x52545053' 2>/dev/null | wc -l)
    mcast=$(tcpdump -r $DIR/$tag.$i.pcap -n 'ip multicast or ip6 multicast or ip broadcast' 2>/dev/null | wc -l)
    dds_ports=$(tcpdump -r $DIR/$tag.$i.pcap -n 'udp portrange 7400-65535 and not port 53' 2>/dev/null | wc -l)
    other=$(tcpdump -r $DIR/$tag.$i.pcap -n 'not port 53 and not arp' 2>/dev/null | wc -l)
    echo "CAPTURE $tag iface=$i RTPS=$rtps multicast/broadcast=$mcast udp_7400+=$dds_ports non_dns_non_arp=$other"
    tcpdump -r $DIR/$tag.$i.pcap -n 'not port 53 and not arp' 2>/dev/null | head -5
  done
  # -i any: packets whose interface is not lo
  nonlo=$(tcpdump -r $DIR/$tag.any.pcap -n 2>/dev/null | awk '$2!="lo"' | wc -l)
  lo=$(tcpdump -r $DIR/$tag.any.pcap -n 2>/dev/null | awk '$2=="lo"' | wc -l)
  lortps=$(tcpdump -r $DIR/$tag.any.pcap -n 'udp and udp[8:4] = 0x52545053' 2>/dev/null | awk '$2=="lo"' | wc -l)
  nonlortps=$(tcpdump -r $DIR/$tag.any.pcap -n 'udp and udp[8:4] = 0x52545053' 2>/dev/null | awk '$2!="lo"' | wc -l)
  nonlonondns=$(tcpdump -r $DIR/$tag.any.pcap -n 'not port 53 and not arp' 2>/dev/null | awk '$2!="lo"' | wc -l)
  echo "CAPTURE $tag any: lo=$lo (RTPS on lo=$lortps) non-lo=$nonlo (RTPS non-lo=$nonlortps, non-lo excluding DNS/ARP=$nonlonondns)"
  tcpdump -r $DIR/$tag.any.pcap -n 'not port 53 and not arp' 2>/dev/null | awk '$2!="lo"' | head -5
fi
