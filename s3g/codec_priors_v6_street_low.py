"""Fitted count tables of the version-6 codec's prior set 2, 'street-low' (generated: do not edit).

Written by ``benchmarks/fit_codec_priors.py --version 6`` from merged S2Gs of 2790 frames: renders of
campus-small worlds with seeds 101, 202, 303 (all sessions, every 5 m) with the
car-forward rig at the Cityscapes aspect and field of view (--rig car-forward --size 256x128 --focal 283),
camera height and pitch: --height 1.22 --pitch -3.
No street scene and no Cityscapes image is among them.
Set 0 ("campus") is version 4's tables (:mod:`s3g.codec_priors_v4`).
``COUNTS``: table name -> flat counts, C order, shaped
``s3g.codec_context_v4.TABLES[name]`` (context..., symbol), stored as base85 of zlib of LEB128 varints
(zeros before each nonzero count and the count, then the trailing zeros).
Changing any number changes the byte format of codec version 6. The evaluation data of
``benchmarks/bench_graph.py`` (world seed ``HELD_OUT_SEED``, the real Cityscapes frame, street seed 0)
is not among them, nor is the validation data (world seeds 777 and 888).
"""

import base64
import zlib

__all__ = ["COUNTS"]


def _unpack(text: str) -> list[int]:
    words, x, shift = [], 0, 0
    for byte in zlib.decompress(base64.b85decode(text)):
        x |= (byte & 0x7F) << shift
        shift += 7
        if not byte & 0x80:
            words.append(x)
            x = shift = 0
    out: list[int] = []
    for k in range(0, len(words) - 1, 2):
        out += [0] * words[k] + [words[k + 1]]
    return out + [0] * words[-1]


COUNTS: dict[str, list[int]] = {
    "count": _unpack(
        "c-kF^p$<S`00!^-|6;R=Y?_&bBpFjQfu~SB0Nr#CAeinU{j<9(X9G483MxlVNkdETs2P}9Im9kbafw$v;{K0wVPd2sB_k%n$HQP<!h|0%B?}1"
    ),
    "category": _unpack(
        "c-k#iYlu}<6#l-w_Icj9<J@sxjy853ANkBlO;hucR_0?0ADCuMSc!$2p+yBnL8V1Se~PRO%ZRcP3_>HK5F`uwWBuqyMOa`(1XffKLEkzP7tY"
        "*!&OU2@ueJ6dLk&5ib)$)KXtxGNV*=_V>*&TvluS4k4J_5YF<LtghAWV=z+{vNx)VrDPYYax?O29gHVOX_uM>x8v+*2pfVj^FFo=zq#YC^H#"
        "%$b=ZnmNoW3|OvM3ozZsAp{;Q%p;V1h--nZVE&fo(VWjoT1gc+6iJ84b&?;aWCdE6Q+48`UEkWC2qhZ)UjL8BUYeO4;!j77!y?v+Hn+mROnm"
        "cW8!Kn@F0#7%V`2J1zRzNrMQpBa@6!fA(pv72JJXP*VOVQA(tr8RICV&BNy0C*MY7`I~YpQ2v*CPhF){hA?QwGnTRz+1bgtjmWNzg>KOx?*4"
        "lrF(qIDS+sS}lJWKqbHT;rTfbWS-%s7a-*dda+c3mOGSD;1g^|plTM-oyvo~-i3vO-Vv+cL39(XLt}u?`#1#gtR<23^z+c4^Zgd_o)!=;v5D"
        "ItS}<kkYSRCa0p;CWjI<(|~&<!gm4J3o)^uf_c<`Mg7{KD&H8kR^ZmSXQvDc=)SJRfq*v+lX<afO~b>)=Mq9&&r}9F-Fr!WdGw;%N7sIsseC"
        "K;QNi>3%SGb6!XS6XV<GMmygFN?!E#u&e=goV6;Opp%*8u~`L1nZqK*&?WHA$gE)}n#LsF-5HOk>c4kvQM)iaB!9ELm=VJ6Y<DnM4Hot0bB|"
        "0)uOpQ)R_1nkk0Dqt2TyWRmywI^{6o(f9b%j5`-!oh&W_?zq$vl0*Jvy&qvaZ~G#6EmdNB56JvM<~Ba>=iP@48*WbNDMDfl_c6e55~V#8x7("
        "$1&b$%BLQcLugPw1#;Jfa0Xt-8R2Th0JQi^or^&Bb>bEZfI@Nx=rC9^>mB1?_m7@-!N~G2Vb-r3tTa3lc*n&&h-~#Lm*l+5SNy2+0&ITM$v4"
        "tD4M2&ikcrU{mUV;;bKK0)#LH1_&Q_8y~?3dUx^<qs$9}l=)>}T4$J|r{_*2~j7ePnFLb?gx00j$E4#6)(hn`-iNEppb>;qJmn?=4JR><;B}"
        "P>So7R5Q%9dJKxH54#n?R=Hc~lPe=_%1D3J58j(ZPpVC8su4YMnJMn7(u9Rh)gmTT?rn!(P5n~GM*$ziY8bJQPh;6>tCFPuX$oJ7)P4-u=8a"
        "~*5m!k9Ny<kwk;J=HIF_OX7eaGG;0*N;1<Z>F%d%cc*r#uI;C*V61)Gkyh-(EjD&mV&ED`<T=`bKES`@UJ$5?-JZ*`5Knnp`g&ov#R&5>3=D"
        "foiWh1+o4Jn8I{Z?C%bqeQtKQ*l_>MWshQ(a<a@#B!m)8M>ACNm)p1`kqBs-C{15Wz`8Pto0@rvP#jq?xi6Z2djC*JXDQbwXJtlUH4ogr<;d"
        "5$~1JbmEJ$zMX|`*oKA4M@kNjJ96j4su#AtAFNGnE(72jUF#csclg(4(d##uXM^U-yGcQw{MelR(PT@;530m~jtjI%V(bv@FbgpbSJU1F|U6"
        "?M`e(-qmJ2W?=Pja_KoJ#M1=84aUV7{h9^VT^<dETddMd5CdC37{CYsy|JS)0i8eL!#e>Cjy${fVQpYI2mwBvhu1^=P*q49}dlVTByMf{_if"
        ">h>6&pOPJhaWRZk1+$iv7kF-il>T35t4DW66MrG|YCn_V@UtgT&_`&Gm0IuT)7|`vaXfo6ZIVhnpSnpk+SEusLMyNef)g$1DIJQP?8{kqs4l"
        "m}^Yso*=V_^J=V`5<6X%9KU&dX!zLUw)EqsW6;FxEPRcdsg1&=OqOH`C+WNgO0eA_yFr20W?*3i}e2^rLWEslsoTAGYjK`rVH-ttZU9^fCH%"
        "lOR4^s#o;JzeMd++lubzeb!(@M($pDiQ|%0|4r#H~"
    ),
    "bearing": _unpack(
        "c-kG5TWFkB5XXNrbH4NKZg!JwnrvciVwz3Vv|do8LO}!zYA~f@i(s)}9|X~d_#&cDilw$HN)<6G1+TP<A}R_(sZgwlmx|znJ}9-+mcB@(f+7"
        "h1&$4{GA7|#w{4X=hi6-AQ>E=Dg1!o&p?c!DAAzDOg>$_{7g1>@C^VNLsoHQM5<qP9UqfJGQiZ015oSKg;-^n7YIWO~=amdLu202aEnd9NzC"
        "SwfgR59Igf`s8cJ!YiZI&LX9SW8b4r<KATTR9W#v$;LPJnppfQRg4y-u#X6le0`Vi>A6bY4CQ&*`M++#%bqt<d=<Cf;WU7iw>8S{?#nwta|?"
        "1ITxI0iTz&ZU*}Wzh=z)(C=peoK=fR5QTeqfY|VOt)v%5vpvsw9vKK;%Sgf3_`cDmW#2LxYB|dOYiJGN2R`FW!v9ptn+!33ZVMHi`Dr(*h&U"
        ";=p&IZ3#)RyCS=jn=XgM-Gc`ie0&GbJFhCPo=nseCy2(D`B1iW|=c&pSV7cF^Y~iy^r*C%tRNV_ZbUU*t9j?gA2JQ6RDoD{f~E>yu%%7dxtI"
        "V9bI{xIUGWDW;jM1gRJ&0p^+1?QLAguQn)=RCAIYE1$P$&AmOu`(_<H9X0M^lnHCa#flHHMY)T`BnkPRb6hR4G|ijF6D~%zShS_fG}j2$hTM"
        ">B9jSD_C>XJu*NsyZm#X2$m}L{&xkY8~i84U7`LKDbm{6z^vanj~6UBB9^QK+Vs8_D^&P~?$zV|%Vq}^h=ORWxO(u5TQS(h%+^(h7R)jf%x?"
        "pL?l^qi~lndDieo0FcuDob#@w5mz7Hkf3aACrjFdb>RD6z*j!?zYUeIi_K;Jg@A2-Xy^vVZdH3n~m{Y_`YEID%ISp^r)<vt<ftPc}ca$vPNi"
        "B8zQ=jSJrLHiKdy(?ZI|m+f*0)0|O%lyLBHobEA%ySYn}wo=Zk8M^eZER(OEBHTe%q?JboL>@{t4i%yj7b1e;D8qXAyOvzihc0`19#W-T@cR"
        "o|7I*_@L`6CY&yW3X0K4dcHu$)LQCVmV~YD&!8rKWKBJI*oV6Uzr`-b(zJq=)?P6%IzjZDOEJ$xeR<H}GfZKcU6&Oi(^n`RxC7taN|"
    ),
    "range": _unpack(
        "c-j??u`dKs7{q60-?wk~xJ}kAOF?nras>*a61_%L{tzvd3k?yuP+TclS_P4lh(c7Nx<;iE3XM=p#M8_)GxHlR<0@s0Z;wNw7vU*}!>RBx#C0"
        "?|hqp|owx}s<HJbR$C>-QLE=a@AC}&WK^EfW8VX=*k)UYpfGOl4Ti3u#CB8G89R3!`>cvY|gaodtq#r7fV`{KE#u2VnKom0o@Jkg4Fr9yQrs"
        "H@hd9wo1wL{sl#ihq0!Hw7a02qJ~x<l%KGolvXF^yQR`mRM3YEVC?f*usP7G|oyyxEHP++t|rNe;dD!OV}F^2r>!BDTd8@#1NguA1#k7n*"
    ),
    "topology": _unpack(
        "c-l>Q36xdkmG0jA|Mwa1y>(B`6jc;OF;o@Qy^3`WPNXnGsX=A1(;zR6wt<e4wuAjl)_a}qjv@|0Bpn4ONCcdSA;b}9R5T7m7jz;+WQZUdi~~"
        "xHsHpGTm$iDm1vQ;}&Ohwo8~(HDV`e{xmT`$my$~0bPHSt|*LVv)kRGnEXW~*jW&T-5tJr@P(oIoUN}c|FrZ&IJQIJ&V8um{L-R_G_b>7io_"
        "RX|D@Hx6iJ`$Ph_p&U*fW4IWI~*;SlGCUs=R^7rOd4$FK!=f=;M!D&mwHM3QxOgIPj}Lr(#7Qc*NFXcPV1@3pFq;6_*p{>9mcPJSXtd|9Bcc"
        "NQm-cx&*9Q&y(83}xw-OIz$DupYYqdXWv@}jL-@@g9N-nMu^ee3^ZOE~^^0fmC$&t@muQ>C0z>E6*U{f+cver)^2>~AurPOOzAe*<rNI>VRi"
        "18P|3#h-gk1^6{^vp&Id@k;ISS&}9Q{?u6U*fh{Vb%2e8JObLXgGN3}2*|Ja+NFKav2`DY@CFsoch*(wFLB3jcvA(updiZ&A)~j%b~fSfi9R"
        "ByMU)*zRWUNlJL&d{u`JPt_k0PY5s;H!0Hgcb>a@vGHdUB;}=Xv<<=38<=a|3gKLQ4%K3{pCLlz8(VxvHwo4geC}-t7{j~s8#Poe74&O!xer"
        "(81|`+W`lGqdyY8{NEYGQXXfVeUd0~j1?{?qN7d;ibypGf7P&Uc?Rt`vbYf%<Co!~n8E4h{_-!~)cr)Zg*s9O;htZFsuD@u|ar@ycwln;Z39"
        "nR@C(RZSSmso9fP+b{I%7k)F9-I3HzPjI)qW(sx#c%R71(m{n7;YU%N6|U{Tsn`rAjnxjH?wb{)gD2cig3?$>OT@jv4s8sp)q~FC-5=dR*mP"
        "oQm31RQok{wQ@Yu=YFC=K`I`$qv3v*AvOUN&x5L%yTBon;0CpdepCmWAA-M71Xi#Z5R&qMF(}=%MrmV@D$R8HbbZ(~nk*H3jy1sHMT02AzOR"
        "av2wReej>n}OO!$*)rw*z&1IqUD_(0r-5EZCQ@a#^(I<3u&t6cz?}mXuk8R5hRZi9Ep5+jW<e^Lkd=sDI#07rAu5`}azB)-ubgzXcPvXYm_6"
        "Nbhpxk$SaDopvk;qm9D1@%g%6S8zcW@P7BCt9&<G%ro6e4sPR4eP7F?^$AT+(Z@6!IYG2gkxZt0t*LN^UgDL!gez$_bY{Ggbt#(VZPq7p-J;"
        "hqQkYKBtHP{h0&7#n<2lvliX2i|$*6cfTJ`}x;pqrXg+Ca_FV?b;DD2}bBJD(0ERl`qgk?;lOJ^Xi_amgq>1dtnaixfl)uNm~ED5EW-|bRl_"
        "g$s|4B>~c<@+4{n^Ib8)FEkr1Vvv2p~hBbFS9=6*P^wg!fBvxLFkBgJERNYWnAZdi5|WL9dMg)6ORXukS_^0I^mu)r8bF(X)qc5wZ)E|XMoO"
        "^$TtdVHs3A4joM&*!0eh?%N6}@>amr&TK;o@!EbjwKF94&`LqG~8xK)8p`_eYP+#$A=H3I$(+e77EiSFmZ)Q9p^0R2W^m$6sdOw8z%$Z!zXq"
        "=2sv?hosK_`dRhDZ^ikdmZ{2K(9c-C{^V|3Rj6{gRBXkGcYi{0jnDz9*!?$!|P8;r%B?dL%0TkT%MF!kvcIBk7m{-<D`yAD_n)G7O&eVY;*n"
        "Q}tz8ipZA@G(T7R6XX8nLYgoja*fbWICClYS?zKYAT;Ct1oNFqqq{7pb$DzLIAjQ&<S(Rqxag?4{|S(S|JzV(48ZFAq6jzcXs5d5Zl=ZTUrF"
        "dwF1FFBYdzn}Rs47QJ<`pL?2t_Ry8hlsE6_MK=oh4gPmJ~YNSBNPVtSPfVDodwsC(kuIXuGL&j>eHYkH!wL%533P&4IrZnGj-$p|j-G}Z)vO"
        "0G(a(-J+m!iN+rInU#cmF(<8lyR!ZSKQUTd|!%^x;*7gAyYa#(spe(vWtP!(w0NN2VJ$sZ9*6Lmz3VtZs(6MLh-7jkx7J{O{AYo=73CpVBbK"
        "80$-rVWxdt<`Kb6l2X-7pg+A^<QEIf5fep%C0jNMdusuYtawCJjJ>A8qrnIXS6Yh#=kpHTM-s93NROS7giq%b%fOd1V+S1aqJy0F}qy&2MTq"
        "(8b!azT&og*6U4N~+5x@!;}UuxFjfS-t(GT_1Pz+2yhdIsf6t$LhA?21tKxJ19d@iWXW_ob+U&l7agrqI(QE21Jd=X8{Q&Ef(y$@#WgJqgT}"
        "V)MWD^s4xuX7o_8E2d_T{{1i1nR~lHw{rr%-QoSi5xtiX*EG<X`h{V{n*~3bHUw(|R3f5tI`#KOwvr~NDcB6j1Ydeo$2gq}(E-$N7Ofzku4@"
        "p2@Nx!jSu=qy*Di<9tPs5lXh9rbOk=E`8;TeK-RtNfMrZXrp*$D+Ddlys6~I!I;y3gbJa8lT>jyP@-zm($4Hfrq;Q{F!{E-|>^ZX}{w#Fd7A"
        "EQ(JKBZjZ(6pB`Ed*?*t%~Ra+3A!%J|0{(7VCOd>9W!i)UDs02en%7R48jh*=`R+yY{%pMDMSAbS`fRvEBjxsf%>KP>(;X^cZ*9gU4Xm-v?@"
        "T(Re?JKu|R-EH(6hk@EupEgFeg5wao}+O2j4%=)&V|2C!cEwIxtoe$s?KbW{tfExiK9&HZ-?b_io{m|(h$t%dJfVfZ_^&V6{yEF!aEMY1nZB"
        "*m0VH%2Nlr&l!$}&83h4twV^chKGZ6V)kh{byX-2w2uhV=zqeQ8y973Dy}_nP?G1Z-|v#b~R{EoPZB6bstm=wT^!T4)4qlSgeXW$GyADL#k|"
        "@hW!R7zS<Uz@fDU2ybwtA7c|J)Av0>g1%l5Ht%s`^_lou%m}?x%QFzhk2%G-t3CZ|=`vL0YZ2Y+0H&$mC3G(rM^V-f{YX|<fH^E*rn5E}D{k"
        ";ZX;9x_%3~eD41QAn8KM2}Ml2P1e+cT%A1Tr&l9Zs49uASCVh1_EP!li&d~$Kmng9d|2KG=UTCDhanIX}m<9I<G5POb0EUl0}?=Zc?81XzP&"
        "_{#@CF9ZBFEJ!}F{VsK>onetD7fv2=@tavKdaPQYS-~;4gMHLaz&V!*7%b3)%XGIAqGN1;anNYo9J^cMcR}ZC+>IQb(ipB$5Rk33VTrL99Pv"
        "WQ$0x})+Qtpl0pdQv#5r52e^2(lO`D-qnU;h<0(UI;qF+(010pzA?4WF>tIgdz_s%DUj_!oJR?unF?2z#2?WT4lk9;4zDAck85EwFgf!0A(l"
        "RLqbVC0+MlElyqbqB>kV5~YgF|_<mVSa2#>n<&^)J-Ym(9gnnRdF5J<rrhSn!M<8rC<0v^bJ-GX;Q9Whro0jFxPpa;c2OO`;LWPyq8WbfXjt"
        "G@}1$>y#D4=xHf!OQ^wb{svvk$!a#3J(Q=v`r@&4(W{F5?KSo=_MUT+-r!Jk){Af?i6tW;KUs9I_0>~TNC8V(D%I=3uBfU#reo94e=^<ar4_"
        "L&uSH;)Dh8liW@Z&{C<@+ldWlW5G~{jU<^`3smZyo%t@x{Z2ceCn95g}6)M`*h=AZ=;;Vnt1(QiFaWTOOqMFh15AKKtpDD-mD)Pe8q%4UE9^"
        "`}ak)1;K?<sN&!L17(%49}U-ai}m5`Bg%5C{JGQ5&AZ{8aN4f9{>&T4;g#FV{3z-6gg4nMq9ZaXgor@O4d2^0EI6z)s&1wwRtcAX$XKCYdwD"
        "?fIF`b3S{L3D1x>=eD)LE)>YO8*6t6q&=^Bgcue;pzQz4Cl)O8M0fqGfEK)imusHekk{pH<teZR9#3E)|!Fs`Z@!F-$19H}I-5O(vMNpp?BC"
        "6i63EfRDk9-V*avThoDoKXCXVx`_LH;I~)^DLnM(GJ@s_u&*)^Lw&(u-a@$54cud2iC8p>^)Z30N-zbQGwis?88HAEY7HpHLwa9jjxs;}+32"
        "?P~<qY*u=m{a<2w+Cv6a{5=6p!lr&6Qv<meT=6vW<bE8|Qvu;$AtKAwuRH+y${2=buc=-#$D*^nLhK;pU1sbaV5;@M7CNS6T@piL`>Lb-C#)"
        "!eh|;!GJ%}YMjl%-pZlU4+XUEfKfi}6{O70eyjt0i;1`9UDi0nG+%IG6;FF~dA91~azMQ_K{bKF)QrKc|CGxga9eYKrs(@|*+QRV@nC3smlG"
        "cH2vw;crwEWwv}or|>-QO#*f#tTB;<4St&p_`=^u~Kx2)QS;yQ-oM0?@CVp>S&Z->*=Cy@m79$cQFU?Khn1ddQxW7g%ndu!J<*1Rf2C<hs;2"
        "#$uMJk0E}m#+GkJzHw_dY!dCMiNwaRmWd6~F#-qq*uyYr%#3QhV6Cfu{0$z%*czdvn^^6^^RTqbxcPnC!Cdy}l;Yf(>bi%g+Pf)e-(R}<b>h"
        "g%rK6DNlxZ~SqSX@ZpRzIIED55Mh(IyNHZ-}i2+6Y2MfuIugCNBSnZj`i1+uQKu?qHY>Gq!x(=`;G?e5XB#Ur|p&2cLztUq}v;Up7M))|DG{"
        "3dCA$UH^6615w&a3JE5OEg}3nhTj>b^U~w6>>t3)6e;ZIiUO|z6jRT})wh&RA?Y27>}`cdPG+MOzHoFVkTZEFaC&T|*5*5hHLp`axeINBd$6"
        "Bmqw(DV1f)2b_%wumK&B1@BRmI*MnP{`FIW5`v1%8&KbhX{`wMK3x5>+LA*cyHGUZ@7=q9E5qr!28n@U50(u0bfl+FlOa#-Ox9hm4LPq%WH*"
        "MFhW{*jPAmE>H+;x~@gOK~v8lb~QwqzWuWlLI2#;bwUzptuitxW_4A5K5xd_m4Cx$?4Z9KLheUSPF%DmG$f$Ep#>t;$@GJtZJq6k|P3fbGSe"
        "=i}R_bUvwziU7?jnn>z^L4$L7a{JCmdMdzdt2y%6=uiANo1$9SNF+U#~CpciBp--He4{}s*=&lU+pzpy;PNg&aztPp$AU3sBXb4c?X2{269u"
        "4^Gg!XVTr54ShfCjX<JwS8$UTWR#USvI})L1%JN2kCt=Ffu@w0j5S`D>~>;$;ypch-Kfohgu+4!%E>b*QeWoYSH)j!B~<0q=K34WTt3iQqP_"
        "5y=7=2WKZYq~pD15{M5_z)u+y^Y1_=67k*WrpTcq-|)0W1;UEnb#z{_LTflS?SOQX+XgwSZ?RkhAc9bbzaCm;<Y0UwH@FU-*e$4v>p=s;d`l"
        "90e!S`mA*phZJRQ(-vJHB|ZxHA*UkguBb!$^1UKqK-{L5UqpuuLafX)mi0GB&Kmv)d+1MlB7ErK{cpT06dS3pda&h+hcS)12*HU>7{w8orlc"
        "Gor?67=LK^SXJ6v4{#N;xTj;`?0h_iaGk;iD*B+(bF}Ern|9$wkFgxDux68bxc!nX=gM227|@FOX!UnzpI5F9|U3kEYtcZwG*qFEu0KsH`77"
        "jFnSI(fh|+iq#D|R#cezSf9A?!C#mTOENbku9x&ccp&ykx^j<rMYooFL+f`(dem)*<#bShz3ItV=X8RJ2sBXeT-lV=CMtc;kXFr*qV`!ZVn8"
        "zi$AfPsI{Pn}>LCij?0XH9MgeSZ6Y&tjDCiH~(-xuk>v^a_WXu^Ws?O<R3tXK^zg}3rmW}EhU=u3PagwyyW$qBmeF`M`eN2rJ1JZyj+><IWP"
        "pYe&QE*lJTbMDda;Pd9*0t?6kx(NIH{~Ua78{-;TYP=nSAW?Q+;&XQTC)0}f<PO}3=ppNmc{_Be+WVx!b}r3T0cEIf4!;IBYKD@V7U@E+n3J"
        "4WvyJ^6=<;%)3H*J%LYId7M+2u!%nhZu&mY69;_6veyAELPhD_S{`J_(AEP*4De}EUq_;u<^qjgb0=aj&ICYS};2Ybgk1YtIvZ70SBfF5)-)"
        "A7j8D+;z6^I3?Y&0E&#?a170JFNdF&3A>m!?yjm8XK(FH1=!`fue=xJgo2=b{14v6}JxXS&>38U6<qdqT~f=m>j4s%|eRzCV_UARckWLycZo"
        "l`n7Y4D6s}AfJ>`Ki_QM!WVBvHcC=HIK|&7I$xDnh=4i=gzYv7>$Cz$KTaG;HOM6k+UwEo#j%L$Yko5;0ed*u}as_}En`dZ)h<e>4J>b&YVn"
        "7UqXfQ2>`VPY6?`)$h8H(!>tKU<A>6e1;4U*2Y9509NIAtm4^mB~m{!(j)clk>2vH3V)YG{iT?RfBPp5ry@J09%@OFjhZx+Q~UY4YmtiP1V^"
        "brqLm?agEevWM=rqssxkpRdK^jT8?E+U!hg_$pUl%T)IJYUq!?ioJ^%iwAGXiy`&UDe?E|d-zl3t$?lyXgnQT2p~mbg43bnd_8><u}B>q$L?"
        "?lB%K@d)#?pQX}>i9lp=E43Agn@wH4eSIw5h%^-ku{9S}Yt?m%zCL8CDm?16}WY{z@vN(0=4bm|7IKh=H0gWSQP{8OID`;%CI<!CLJdUP@5d"
        "}3~P7vs^rU^ZY<RJuU_j0v&dODWuoJa3QQSPo@W4>!;N?GRaKY)h;q*p8qlAB+m1$(qdlJ<9ZE#A}hz3kH{1+o@>GHtJj%*~(^>^C;a{&~w1"
        "=jx0Zkf5BVrb%PvtCw^dTjQm2(x7cy9XK>_wFg8#|%cZPPanDFvzyROIlXkw2o8bqg4|j!tlxIR(8<p(*a=oKXnuflEUPK!YMBv)=y$G!tuj"
        "Je#y@u0gB3hS~eH9{Ot!d)TiK%mM+?(8+hSm2=(4#dN_+jfuj)x+_u+ig-RdCplRCJN69xCS3NRwTN#8`bv52T#wfy7r5J3c;;=;B$`a|-td"
        "+~6`k&5Iu+oRJk5c0Dyh!P3bll<6|sX(G!OO@4LE5H$|^tS*!B=o>uTL1AeS5JDKTV-TpQ-jAcX89x}KFiEBeAM0{_d3f~nA;YEDBS34FDVo"
        "a$Ywc-@-|ys1`t2pql__n=Q;xz>)}(pAGo;-h(WsklWPjMx^Ldtn(72yPd^(al)d2;Dm7?mI&k)$nAxOtl*f0RL1s9*Ir)SXAy>}TIZmOq=N"
        "eA5c{hqG1lknt*NCtRXjedZ2{Lk@-qj)mwcktU6!$F;KFN}Q(y-U2y);<He1J%Wun{f<5G2IbW4_EOus=`PrenntrR<6H0@|7@a&uS3thII}"
        "*JQCP>`|s`bUEse?Z%MJ4b_Ur*gmgPU<52L((9L1>jYGP@f%ci#iJNa{>;{%GHrVFt=s&ZHne3G!opziHipcV9iJrVP;2(&+LA2bTtdH`u2~"
        "5BYF8iv-GDEGFn`-`nErG@rUOQjZUN&UpN=@34+Kb3;YBVOc7njP*V+Y5MB^`%PR-r9QY4tr#eh5E>c}jZ8gQ?*z!~h0z*hIzf%^AKG_G9#%"
        "4k6cVZ70wiE&<$tkJ^fM_GzNqNEZQpD!Ej@w9~d&+f$&O;)>JB`hOlsfzy3SZE@4p_9~`a#S}lD3Z*F!wScEE8Aii_=l3v8LwV$=0Cw&5ZbR"
        "~~`aEh5a&jQ89+A3s;-|rZY-qF;f?YWHRT^QyTnUcZ&q_zZc!KV~)0S!cT#}ZXbrzBj1=YsSC1dpp**~8(h7W;8sg=En*Q^W<vNvA!zfKcW&"
        "&0C5BDlh^@@Jg2TG#zGsk-bIt^38lbM?6W7hpgr`a|5PCqTLO;jUrZB5x(AxazUZ6g)2bk{-R04*+!rm+Q1C4K2L`ZYA^EQK#O?<t425`Ls?"
        "~aF*-?`}!pbK9x^DLv~%71K}b0HQ4%=M5<P$(Q;#lM{BCM#)%7Ao=-S6dJn5kSNq{?{T)!sVC;+ZF$j(1N)vT&hg4G>LH@zmW79r0s~%-=RQ"
        ")+Uy}W~UOOVb+r`>`_i{*830jtK6ECiXG@UZC3X~j;Ag8hhFot>Y(7s*Vvmm?lafFH>|9Kmz=D(41dh0{J>;}DPiF0`JjmE|t3C@#G$P)7kS"
        "FO9gCAHhAq2s<in;0NJPbdPXfV3mUFGMo<v^0?R$7kItq){FTdM7)QQ@vyFj6W-==THJGVvWWOir|=q(3uUgB4Tg{HBmzHS{*uU!OETBVZwI"
        "`<@k|r|>s=Syxw2Z`b66}o?@IWz#KuM^*_gm?du<I10vi*V*t0j2vfm9S_oj;%L>>yKJ_9s;VxqBn_JI*&BnValGLf3;7~~S}D+6B0f4c%6s"
        "LObb@QldpPYL@)mMicR33`}649dhi0l|Vs{^6nOxt%p;#SE0#Tf<Ou2fta}w*6mbm12zHe&<a20oid|yeZ@x9iN2MEefMuj>G8F)Ij8b*{zT"
        "8xEpXcIk?3Edm%Run*Ww2{!}7_p&rH7%(6%f_Sv^mU$^<=R)2`8Ckd#@UXyNgh{<YB0}jQ}*{q)k##qgEmgqm_nm(z`XJHooC-~Xi@cWFOd0"
        "w+oQ~->p3IB=tO8q*dw&B!hy&?XsNcDABhxKW8Y$j-tLjWfDTtI#&Y%Kt>uG=ihPWB_|3YSg+!u~4GR%llDo$9$|^=)Y|g~L4Y7)YF2>Es`p"
        "8?&K-_kyuIQDgJ6wE*`lsW_N)?M(Xo>Go2R;kHuxCUlthGia&!y^cNzlaMa+&=~6*iV5x13<zvT1s4yi=vLv+tD2vm6%^k5>U+Ekt!U9I>m$"
        "IpqBl&xn=i+8$PD}fNI;HcdZ<CUdSd!aTt#=>`Bjft<5a7x;yzFKRK5aQtbV`CA%U-i{Cm(6zhShq?jZj^D4N%K"
    ),
    "edge": _unpack(
        "c-lo+36NFQ5j}mE_x^u>oxi}WFoQ4*gTpQgD2u=-$Rdmif}j}61Wd%JNflAiXpAd@8{z^QjWJQt;D%+4ODd%##v&=yA|w@KG{!`US}K-%PTz"
        "-y$N%%^{d@a%pFVxM-)s?MuJE|o;2Ob3gYV!ri!R(`QO5`QF+~V0Jo0Ej7CByn5(5#(-}3yfC{4K9U<}?d*e1Bj;AMkH1<zZI!_&Fm3`$&;l"
        "ZcnaH?i9y!2`nG_luk^@5w!)zc?CpC`dmpp5ApVmY|5S{OowR)2p^I#=90XvCE)>8|VVAF);YON2f$#rMK~Tv9=`eqTe5bb%=RnJDw4I7xxH"
        "07WHv!`Fft|65;lU-el3l(^qosjvUq-wBap_%LR8t_|V|O2>Ts&Mfjwh!HkePcQr~s8HGuBUAX<<f+}8Cl&%%I#`IbuWx{JPaqHsG4JH<mxg"
        "yzcVuUik7|5+haMM21C3Kbx^c_Zg?eYffb$Hm~VTZQ_yB!0$!{PhbRDvar8fsyTXM#K(Z(@L1w2CcQg+UyTxzu1Zet`42XNO=8{whTCQ{!z<"
        "R5udShQWgld#$4Kip5U^H%FL)%^n3@m$71Hvt)2K{T)f8^JSV0CX$zXo^-J#QhSVS6}dqYk=W?n2yUz(FEweC7U^JMLL=mfm|2D&JhPVLy8c"
        "Y;Jbt@Qo-|#vFiTz6uo<}2U#R2rJU$V;9pQV}7U2-w?z!PkkDVT?Fq=H95>m^9^79O8I7t@Di@N<@;cr(u+$0$y+<T#7`C~x_UkY=v!|;^bB"
        "WzRZN??bAl^~w1RJQaY!711+7%A5&moBw5_nae&FDKY$zupyv)Rs3f9utUJAs7Sc)KR!vA`j(4<FRT}tr{rXJtim?+-q?nE;xL*R?~wP1Msf"
        "H33$Te1;P3lpLs0cmOdI;oJLf_B^DRF;T-oDq=yzJ62uyh%)!qRwMuLWeP9)@*#_!EnG~o(qc`FFB9wWqS0l(miBqSA@x0eTR}2Qx!W8twP_"
        "8T>?j4TT6w~R_Dp`p%jbG>o@ggB?+VOHUlb_-3UcS#VQJ}BY+8dwsM;Xz}<|Vc*A`OTdjWhJAie_~4<m2hvVT|Jz6Z=K-7^^A{e&$0hHj{b#"
        "9DXI(@39b%8(bzTFf;JF!A8MHIUY7b`K5`OoR=1wo660rDLOkm>+5Zyk&g|}dS69jv%^mX?<L$eQ^rcC43?IHsE5OQq?H*R%RODh>Shh_6J_"
        "`>g&=KFo~)tae@R_7sA>eQS}8uT$0=I$I>E#_p?Fz-#0#!IfoQSlZSG(rr!wm4WcqO!h1*2^-!6DV@K}WRvt+>x?r+6GbhwQt4Ml#Fq{aeCN"
        "u^a-FGTA@p$`1ls)}uiv7IuT!5=etVgPq_1aYpSlRgzCbELAh%zGb^40u&&`FW+&Iz>gAWGP`AB_yx1Qh!#stWLHsz@28kp?*5V^(cfHdDmH"
        "xf(&J-9SnFf1E$Qc#!G@8+-`6*z7Qt#O;Oap&0xy(yN{0KLljZoX_gLN%5ORX$r>pt4TOYZZt;-A9}Mm@c-G<#i(3sIx7cm)wx@;WdMG?G7m"
        "4;Gm3|-0mKklG3jCU*%>UXjM;{0wTu04aTkn*-$npLw{pnH*X%~xl=0Msl@%##DI2_ZcM(1OX%=60WuXLflGnVsY0;4vvaMThWynwgw5+bxs"
        "4}Vq*w@I-k#%(mGO|HA@#;#$2XR@Al3Ky_FoQvOjY_uq;3nC@;iJfjtGllRt%*9ipX?@9Hufd;VJfpR&q8>Asp05~(BVTrMC<@y{p${9U%A>"
        "-P;es}_pD49ls&uR9!x{ACDdqlUPWp=tm;bvnrY=XwaxUoPt3kB+Y3;<cI1=MKEbCY$BD0{%YA#4sq6K9cCdV-AYzY$n)y=C$CUIqva-KEgN"
        "b#y<?Knne`KpYJBUw1hc-2@F%zMHw^G*rcG?cFe)UHi}A(XM5TF7D>Y!D6?XebB%+0CXyL2JQ}gb95_NU;^TRB&9?FlDQlfMaQIJ}I<F%l+1"
        "<%+019zYxNIG;_O}uZiT@nMp9HEDSDnke{ch6wFr0j>mGsds<P&wSWsK04FiQYnU{)&4?16BhEp})3j(4oq})Z*5$ZTSh~N_+BrMX_U8|jEZ"
        "<EaaLjP?<X6I=vnW?osK?XJP~I8F*bc%{oRdf@&0p2K=z#DoX19q6?Vyb;uf{V{jFg;ukkzi!n!wg<XfxWBGJKDDwI`IAO@<w0CaZG>Z46+B"
        "tGY_U>QD)i>=&)M70T(e820Hn4}USZTMvmC05v}0<giCr9(^=0fKGQ3&`IH-p#MclI|1vkC_1Z+=69!2$rj@?_A^^DVX~{pNFLZtD30LDKD;"
        "8h$21snyde3Yq6K#KK{yrn8(ig1i$Ys1@-)J0@TTF;`-Ew~&M<4+txD*F274m>C(bKsiU$V*8d$^w#;~kr&;=^@GNsJtf+tPFnJ2VEZS?K9("
        "O{qDk<HA*9J=)nQKOtpzho=UC1t3hCVa&K?h-e~%3DL2JWhs=wnZ!^JG24o{UN+RjQ59!mXJXq39TTEdp>Zd&hw9=nF;(ng29iV0L)BOlhWK"
        "3d9Ta}CS@ggfK#WTy~fZmRoIK@Uo#<A!_PL1t;4V~;v6b!L$5N|)>#yDS{yBAD;d%B#6k5kL6uKnJy2!$dL6(?UCw?#6WlGFwcfGV!nCX4bD"
        "XouwMM7<CAdP!_deFr5}ilxWuZHlqgHXezcOrHsWrNg{rWlHbSl-F4r@v_%vDOZ9==x7flIX6tR_Bdy~#)BEEy*g2=bvU=!JRmGExm_q{kz8"
        "cM2<bu9wK*|2Y;uYixC77^i>%I?J7`9y}~mh`cf4I+^)K*4ISN0xGWe3%htxb;X#$_@`>g#X{+L!Eg@a$jc$|O?vF)B;`$>I5%*AnI7iCFmj"
        "uU>_h7HRZ5=GI-TT#kOWcD`EEEgQJFA;SLj)DQe(Uc%`~#x=P1zHw+eVsOJRe){g6*XoNMc7NnFUMlB^UMP~a8BQyW+EJA-$1{2odzXrbwWY"
        "P9A=*JwQ#Qts$@R`)@n61vb%URBAXxn*UBv9w2q7EsQsM2gKYh!S@W;i^fDx({oUzd4;F9^*t}G^=+RtW|DMP1mBAwN#|t0!MDu51;T^f{kr"
        "H@2}xdvy!ZOT=>*@aKIp|ZI%a0@<@amJ?=2r71m!Q<j8uJlU-_d1%s+k7^6^>q;G|@s-(|<6GMS@;%T-bxQwb|8;L$Fu%m*-6;(0M#na?S-u"
        "aY0h)@nD7>f8*`f(zz=Zq9Ot{l*0L|mg#SJ@&CA)tpbfO9kIsiE%~%CTcOWgN+nt~bhLef0D$bld3|AUb-?Cb}fVRP5tCD)^I@KZ!1UkN_zy"
        "?Wk#cr&oD0w225W!_VoT(Gf&bv=lu-ikf)RGBSnay;|_4<6c(vlE8AL&r{{Fq$Tn^*(Q%_K&09b@_?r>hc#6C*#o^Z;(1j}j<ll}`uo5l{e~"
        "l`Q~fyvD=LzulqG3{qU_2Dcqdjt*(%D<F6vV^6El~|++eX^LDOn1(|UoQn$^>ZNhh7Cgljx8o6ZKeG#$|b(mq+DPuty0L6`Q)9wo;u+71Y@&"
        "{{gTG_umBV)@-pNlCE76HUUb^y60=KJVA;fjZLyjBJ`my;@OsVOTIWP$J@;eCQgiQZ1eIStM)Hemq88@GQuPM_f#0l*M6+k`|!T=2%LfU=$q"
        "Yw3y~AosZ?f<E-{8@+H*173~V?A3`!gJPN@oze^Ys|6BX@NRxK~OfB?5d=<m!RiHX(yfyvn2XUPoo-Vk%7^<RW9q||*5*vkQM^^f?TGOHJ(u"
        "u5eTbGiX*JzuQ20pOWv}z<LWvRM0YJyIH;g2KK(wL8IT4iC7wi(k#V7k>=7XlMUd4~yq>#35zt<;`6KeLU_37A@W-s@v(AKT_^R>}<4DSPqG"
        ")P&+fKO^OW#Oh`yJZ~lxv4a?CofUTu@5>@t_CNgfzm5"
    ),
    "implied": _unpack("c-rFu000dD4F"),
    "raw": _unpack("c-mtE000930{"),
}
