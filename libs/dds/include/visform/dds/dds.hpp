// Everything a service needs: participant, endpoints, topics, QoS, time, shutdown.
#pragma once

#include "visform/dds/domain.hpp"
#include "visform/dds/error.hpp"
#include "visform/dds/odometry.hpp"
#include "visform/dds/participant.hpp"
#include "visform/dds/pump.hpp"
#include "visform/dds/qos.hpp"
#include "visform/dds/reader.hpp"
#include "visform/dds/service.hpp"
#include "visform/dds/shutdown_signal.hpp"
#include "visform/dds/time.hpp"
#include "visform/dds/topics.hpp"
#include "visform/dds/writer.hpp"
