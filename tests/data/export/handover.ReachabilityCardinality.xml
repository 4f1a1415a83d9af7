<?xml version="1.0"?>
<property-set xmlns="http://mcc.lip6.fr/">
  <property>
    <id>q_mutex_handover</id>
    <description>mutex-handover: AG !(active(ugv_to_handover) &amp; active(uav_to_handover))</description>
    <formula><all-paths><globally><disjunction><negation><disjunction><conjunction><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_10</place></tokens-count></integer-le><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_20</place></tokens-count></integer-le></conjunction><conjunction><negation><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_10</place></tokens-count></integer-le></negation><negation><conjunction><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_20</place></tokens-count></integer-le><integer-le><integer-constant>1</integer-constant><tokens-count><place>v_ugv_dropDone</place></tokens-count></integer-le></conjunction></negation></conjunction></disjunction></negation><negation><conjunction><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_14</place></tokens-count></integer-le><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_22</place></tokens-count></integer-le></conjunction></negation></disjunction></globally></all-paths></formula>
  </property>
  <property>
    <id>q_drop_reachable</id>
    <description>drop-reachable: EF ugv_dropDone</description>
    <formula><exists-path><finally><conjunction><disjunction><conjunction><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_10</place></tokens-count></integer-le><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_20</place></tokens-count></integer-le></conjunction><conjunction><negation><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_10</place></tokens-count></integer-le></negation><negation><conjunction><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_20</place></tokens-count></integer-le><integer-le><integer-constant>1</integer-constant><tokens-count><place>v_ugv_dropDone</place></tokens-count></integer-le></conjunction></negation></conjunction></disjunction><integer-le><integer-constant>1</integer-constant><tokens-count><place>v_ugv_dropDone</place></tokens-count></integer-le></conjunction></finally></exists-path></formula>
  </property>
  <property>
    <id>q_no_error</id>
    <description>no-error: AG !error</description>
    <formula><all-paths><globally><disjunction><negation><disjunction><conjunction><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_10</place></tokens-count></integer-le><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_20</place></tokens-count></integer-le></conjunction><conjunction><negation><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_10</place></tokens-count></integer-le></negation><negation><conjunction><integer-le><integer-constant>1</integer-constant><tokens-count><place>x_20</place></tokens-count></integer-le><integer-le><integer-constant>1</integer-constant><tokens-count><place>v_ugv_dropDone</place></tokens-count></integer-le></conjunction></negation></conjunction></disjunction></negation><negation><integer-le><integer-constant>1</integer-constant><integer-constant>0</integer-constant></integer-le></negation></disjunction></globally></all-paths></formula>
  </property>
</property-set>
